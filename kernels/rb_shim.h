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
/* everything inlined: the family folds to one filter and no call blocks the optimiser */
#  define RB_INLINE inline __attribute__((always_inline))
#  define RB_GLOBAL __global
/* the filter's words: __constant, or __global where they are more than the device's constant
 * buffer holds (rb_cl_words_option) */
#  ifdef RB_WORDS_GLOBAL
#    define RB_CONSTANT __global
#  else
#    define RB_CONSTANT __constant
#  endif
/* reconstruction kernels (built with RB_TAPS taps per axis) take a row of taps as one
 * vector realv of RB_LANES >= RB_TAPS lanes; or, built with RB_POINT_LANES, sixteen points as
 * the lanes of realv (the separable probe, reconstruct.h) */
#  ifdef RB_TAPS
#    if RB_TAPS > 8 || defined(RB_POINT_LANES)
#      define RB_LANES 16
#    elif RB_TAPS > 4
#      define RB_LANES 8
#    else
#      define RB_LANES 4
#    endif
#    define RB_PASTE_(a, b) a##b
#    define RB_PASTE(a, b) RB_PASTE_(a, b)
#    ifdef RB_FP64
#      define RB_REAL_NAME double
#    else
#      define RB_REAL_NAME float
#    endif
typedef RB_PASTE(RB_REAL_NAME, RB_LANES) realv;
#    define RB_VLOAD RB_PASTE(vload, RB_LANES)
#    define RB_VSTORE RB_PASTE(vstore, RB_LANES)
#    define RB_TO_REALV RB_PASTE(RB_PASTE(convert_, RB_REAL_NAME), RB_LANES)
#  endif
/* profiles.h's functions, overloaded for real and realv */
#  define RB_PROFILE(type) inline __attribute__((always_inline, overloadable)) type
#  define RB_SIGN(x) sign(x)
#  define RB_SINCOS(x, c) sincos(x, c) /* sin, and cos into *c */
#else
#  include <math.h>
typedef double real;
#  define RB_INLINE static inline
#  define RB_GLOBAL
#  define RB_CONSTANT
#  define RB_PROFILE(type) static inline type
#  define RB_SIGN(x) ((real)(((x) > 0) - ((x) < 0)))
#  define RB_SINCOS(x, c) (*(c) = cos(x), sin(x))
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
