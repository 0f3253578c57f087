/* Dialect shim: lets the same headers compile as host C11 (double-precision reference)
 * and as OpenCL C 1.2 (float, or double where the program is built with -DRB_FP64). */
#ifndef RB_SHIM_H
#define RB_SHIM_H

#ifdef __OPENCL_C_VERSION__
#  ifdef RB_FP64
#    pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
#  else
typedef float real;
#    define RB_FLOAT_REAL
#  endif
#  define RB_INLINE inline __attribute__((always_inline))
#  define RB_GLOBAL __global
#else
#  include <math.h>
typedef double real;
#  define RB_INLINE static inline
#  define RB_GLOBAL
#endif

#define RB_PI 3.14159265358979323846

/* Below this argument the sinc-like quotients switch to their series: where the closed form's
 * cancellation costs more digits than the truncated series, at the precision of real. */
#ifdef RB_FLOAT_REAL
#  define RB_SERIES_LIMIT 1
#else
#  define RB_SERIES_LIMIT 0.1
#endif

#endif
