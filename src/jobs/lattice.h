/* The sparse-lattice study (SPEC §12, the paper's §8.1 future work): the same ml signal
 * sampled on lattices of n = 20, 24, ..., 80 per axis in the same box (the BCC and FCC
 * families' on their lattices at as many samples), and each filter's value and gradient error
 * against the true signal there; lattice.csv. */
#ifndef RB_LATTICE_STUDY_H
#define RB_LATTICE_STUDY_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "catalogue/storage.h"
#include "catalogue/volume.h"

#include <stdio.h>

typedef struct {
    int n_lo, n_hi, n_step; /* lattice sizes n_lo, n_lo + n_step, ... <= n_hi */
    double box;             /* error points in |x|,|y|,|z| <= box */
    size_t points;          /* seeded uniform points there */
    unsigned long long seed;
    rb_storage storage;     /* of each lattice's samples (f32 by default) */
} rb_lattice_options;

/* n = 20..80 by 4; box 0.4 (the widest filter, r = 4.78, reaches 0.88 < 0.95, the outermost
 * sample of n = 20, from there: no zero padding in the measure); 2^18 points; seed 1. */
rb_lattice_options rb_lattice_defaults(void);

typedef struct {
    int n;
    double spacing;                     /* world units */
    double rms_error, max_error;        /* value */
    double grad_rms_error, grad_max_error; /* |reconstructed - true gradient|, world units */
    double angle_mean_deg, angle_p95_deg;  /* its direction on the true isosurface */
    double bits;                        /* stored bits a sample */
    int lattice;                        /* RB_LATTICE_*: the filter's (n per coset) */
    size_t samples;                     /* of every coset */
} rb_lattice_row;

/* The errors of each filter on ml:n=N (the default fm, alpha) at the seeded points (the
 * gradient's angle at an eighth as many seeded points on the true isosurface), for every N of
 * the options, a lattice family's on its own lattice at about N^3 samples: one
 * lattice.csv row each, filters inner, into fp. */
int rb_lattice_study(rb_cl *cl, const rb_filter *filters, int count, const rb_lattice_options *o,
                     FILE *fp);

void rb_lattice_write_header(FILE *fp);

/* The study's signal on n samples per axis, ml:n=N (the default fm, alpha), loaded; a status. */
int rb_lattice_volume(int n, rb_volume *v);

#endif
