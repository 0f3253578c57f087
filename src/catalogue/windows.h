/* The windows of the windowed sinc family (SPEC §15, as VTK's vtkImageSincInterpolator and
 * libplacebo define them). */
#ifndef RB_WINDOWS_H
#define RB_WINDOWS_H

#include <stddef.h>

/* The window names in the order of the family's `window` choices, NULL-terminated. */
extern const char *const rb_window_names[];

/* The words kernels/profiles.h's rb_window reads, for p = {R, window, alpha, norm}, into
 * *values (NULL out of memory); their count. */
size_t rb_window_table(const double *p, const double **values);

/* Floating-point operations of one window value {alone, with its derivative}. */
void rb_window_operations(const double *p, double ops[2]);

#endif
