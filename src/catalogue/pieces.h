/* Piecewise-polynomial families (SPEC §15): the tables kernels/profiles.h's rb_profile_pieces
 * reads, and the prefilter poles of the interpolating ones. */
#ifndef RB_PIECES_H
#define RB_PIECES_H

#include "catalogue/quad.h"
#include "kernels/filters.h"

#include <stddef.h>

#define RB_SPLINE_MAX_DEGREE 7

/* The table of a filter into *values (NULL out of memory), returning its length:
 * B-splines p = {n, prefilter}, o-MOMS p = {n, prefilter} (n 3 or 5), prefilter 1 for the
 * cardinal spline (what convolving prefiltered coefficients with the plain one amounts to on
 * the samples); the Panorama-Tools splines p = {taps}, 16, 36 or 64. */
size_t rb_bspline_table(const double *p, const double **values);
size_t rb_omoms_table(const double *p, const double **values);
size_t rb_panorama_table(const double *p, const double **values);

/* The catalogue's support of a filter of pieces: about 0, its table's pieces less its offset
 * (NAN without a table). */
void rb_pieces_support(const rb_filter *f, double *radius, double *center);

/* The knots of a filter's table (catalogue's breaks): +-(j - offset), j whole (the whole
 * numbers for odd degrees, the halves for even ones). */
void rb_pieces_breaks(const rb_filter *f, rb_breaks *b);

/* The poles of the sampled kernel's inverse (|z| < 1, SPEC §15) into poles, their count:
 * none for degrees 0 and 1, whose sampled kernels are the unit impulse. */
int rb_bspline_poles(const double *p, double *poles);
int rb_omoms_poles(const double *p, double *poles);

#endif
