/* A reconstruction (SPEC §12): what every job evaluates — a coefficient lattice, the kernel
 * filter the kernels convolve it with, and the edge mode — made once from (volume, filter,
 * edge). For most filters the lattice is the volume's samples and the kernel filter is the
 * filter. A prefiltered family (its rb_coefficients_info names a kernel) stands for the same
 * reconstruction done the cheap way: the samples are prefiltered once into coefficients, and
 * the short kernel filter convolves those. probe, render, resample, quality, lattice, time and
 * the OpenMP baseline take a reconstruction; none of them prefilters. */
#ifndef RB_RECONSTRUCTION_H
#define RB_RECONSTRUCTION_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "kernels/args.h"
#include "kernels/reconstruct.h"
#include "catalogue/volume.h"

typedef struct {
    int exact;               /* 1: the volume's analytic signal, no samples involved */
    rb_filter filter;        /* the filter as named: what outputs report */
    rb_filter kernel;        /* what the kernels convolve */
    const rb_volume *volume; /* as given: world box, isovalue, analytic signal */
    rb_volume lattice;       /* the same box with the coefficients as samples */
    int edge;                /* RB_EDGE_ZERO or RB_EDGE_CLAMP */
    int gradient;            /* RB_GRADIENT_EXACT (as made), _CENTRAL or _LATTICE */
    int stored_bits;         /* 0: the device reads floats; 8, 16: the u8/u16 integers */
    double stored_lo, stored_step; /* then sample = lo + step q */
    float *owned;            /* the coefficients (and gradient volumes), when made here */
} rb_reconstruction;

/* The reconstruction of volume v (loaded) by filter f with the edge mode; f NULL: the exact
 * signal. A prefiltered family's coefficients are made for that edge mode. A status with a
 * message: RB_ERR_RUNTIME when out of memory. Release it with rb_reconstruction_release. */
int rb_reconstruction_make(rb_reconstruction *r, const rb_volume *v, const rb_filter *f,
                           int edge);
void rb_reconstruction_release(rb_reconstruction *r);

/* The gradient mode (RB_GRADIENT_*): for lattice, the three volumes of central differences of
 * the samples (the edge mode's samples beyond the lattice), prefiltered like the samples for a
 * prefiltered family, after the coefficients. RB_ERR_RUNTIME out of memory. */
int rb_reconstruction_set_gradient(rb_reconstruction *r, int gradient);

/* The device reads the samples in their stored type (--device-type stored, issue 17): the
 * integers q of u8 or u16 storage (bits 8 or 16; 0: floats again), lo + step q each, lo and
 * step from the samples, which must be that storage's (rb_storage_apply made them). Refused
 * (RB_ERR_INPUT, one line) for a prefiltered filter (its coefficients are not the stored
 * integers), the lattice gradient, the texture filters, and samples off the storage's grid. */
int rb_reconstruction_set_stored(rb_reconstruction *r, int bits);

/* Why set_stored would refuse filter f (NULL: the exact signal) with the gradient mode, or
 * NULL: to refuse before any work is done. */
const char *rb_stored_refusal(const rb_filter *f, int gradient);

/* The gradient modes' names, in RB_GRADIENT_* order, NULL-terminated. */
extern const char *const rb_gradient_names[];

/* The build options of a program for the reconstruction on the device (the words as reals of
 * fp64 or float): the kernel filter's, where its words go, the gradient, the stored type. */
void rb_reconstruction_build_options(const rb_reconstruction *r, const rb_cl *cl, int fp64,
                                     char *buf, size_t size);

/* The filter as a spec for outputs ("exact" for the analytic signal). */
void rb_reconstruction_name(const rb_reconstruction *r, char *buf, size_t size);

/* The value at world point p and, unless grad is NULL, the world gradient: on the host, in
 * double, through the shared formulas (not for the exact signal). */
static inline double rb_reconstruction_at(const rb_reconstruction *r, const double *p,
                                          double *grad)
{
    const rb_volume *v = &r->lattice;
    double u[3];
    for (int a = 0; a < 3; a++) u[a] = (p[a] - v->origin[a]) / v->spacing[a];
    rb_grid g = {v->samples, v->n[0], v->n[1], v->n[2], r->edge};
    double value = rb_reconstruct_gradient(&r->kernel, &g, r->gradient, u[0], u[1], u[2], grad);
    if (grad)
        for (int a = 0; a < 3; a++) grad[a] /= v->spacing[a];
    return value;
}

/* The lattice as the kernels take it: size, world placement, edge mode. */
rb_lattice_arg rb_reconstruction_lattice(const rb_reconstruction *r);

/* The reconstruction on the device: the lattice's samples (float) and the kernel filter's
 * words (rb_filter_words, as real: double with fp64; zeros for the exact signal). */
int rb_reconstruction_upload(rb_cl *cl, const rb_reconstruction *r, int fp64, cl_mem *samples,
                             cl_mem *words);

#endif
