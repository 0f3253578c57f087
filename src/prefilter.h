/* What the kernels convolve for a filter (SPEC §12). Most filters convolve the samples
 * themselves. A prefiltered family (cubic-prefiltered) stands for the same reconstruction
 * done the cheap way: the volume is prefiltered once into coefficients, and a short kernel
 * filter (the cubic B-spline) convolves those. Every job that reconstructs (probe, render,
 * quality, time, lattice) goes through rb_reconstruction_make. */
#ifndef RB_PREFILTER_H
#define RB_PREFILTER_H

#include "filters.h"
#include "volume.h"

typedef struct {
    rb_filter filter; /* the filter the kernels run */
    rb_volume volume; /* the volume they read: the job's, or its coefficients */
    float *owned;     /* the coefficients, when made here */
} rb_reconstruction;

/* The reconstruction of volume v (loaded) by filter f; RB_ERR_RUNTIME (with a message) when
 * out of memory. Release it with rb_reconstruction_release. */
int rb_reconstruction_make(const rb_filter *f, const rb_volume *v, rb_reconstruction *r);
void rb_reconstruction_release(rb_reconstruction *r);

/* The exact inverse of the sampled cubic B-spline, (c[i-1] + 4 c[i] + c[i+1]) / 6 = s[i],
 * along each axis in turn, in place, with c = 0 outside the lattice (the kernels' zero edge):
 * B-spline reconstruction of c then interpolates every sample. Per line a causal pass (forward
 * elimination) and an anticausal one (back substitution) of the tridiagonal system; their
 * multipliers converge to the pole z = sqrt 3 - 2 within a few samples of the edge. */
int rb_prefilter_bspline(float *samples, const int n[3]); /* RB_ERR_RUNTIME: no memory */

#endif
