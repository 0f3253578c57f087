/* A filter's one-dimensional transform on the host (separable: of the profile along one axis;
 * spherical: radial), in double through the formulas the kernels share (kernels/transform.h):
 * what metrics, sweeps and tests ask of a single frequency. */
#ifndef RB_SPECTRUM_H
#define RB_SPECTRUM_H

#include "kernels/filters.h"

#define RB_SPACE_ORDER 16 /* Gauss–Legendre points per panel of the support (at most a sample
                             wide, broken at the filter's knots and at the radius): up to
                             |f| = sqrt 3 the integrand turns less than 11 radians on a panel */

/* The support as an interval: [c - r, c + r] for a separable profile, [0, r] radially. */
void rb_filter_extent(const rb_filter *f, double *lo, double *hi);

/* Quadrature nodes and weights over that interval (malloc'd into *x, *w; their count, or -1
 * out of memory), on the panels where the profile is smooth, each cut in `refine`: they hold
 * the transform up to refine * sqrt 3 cycles per sample. */
int rb_filter_nodes(const rb_filter *f, int refine, double **x, double **w);

/* The transform at one frequency (cycles per sample), its imaginary part into *im; NAN out of
 * memory. */
double rb_filter_transform(const rb_filter *f, double freq, double *im);

#endif
