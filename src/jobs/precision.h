/* The precision study (issue 17, the paper's §8.1 open question): the ml signal on the lattice
 * study's lattices, its samples stored in each of several ways (f32, u16, u8, ZFP at fixed
 * rates and tolerances) and decoded, then reconstructed by each filter and measured against
 * the truth: which (lattice, storage, filter) is most accurate for a budget of bits.
 * precision.csv; optionally the isosurface images of the rows on the Pareto front of
 * (total bits, RMS value error). */
#ifndef RB_PRECISION_H
#define RB_PRECISION_H

#include "catalogue/catalogue.h"
#include "catalogue/storage.h"
#include "device/cl.h"
#include "jobs/quality.h"

#include <stdio.h>

#define RB_PRECISION_MAX_STORAGES 64

typedef struct {
    int n_lo, n_hi, n_step;       /* lattice sizes, as for the lattice study */
    rb_storage storages[RB_PRECISION_MAX_STORAGES];
    int nstorages;
    rb_quality_options quality;   /* the measures (gradient_errors on) */
    const char *images;           /* folder for the Pareto front's images; NULL: none */
    rb_camera image_camera;       /* their view and size */
} rb_precision_options;

/* Sizes 20..80 by 4; storages f32, u16, u8, zfp:rate=1,2,4,8,16, zfp:accuracy=1e-1..1e-5;
 * box 0.4 (as the lattice study: no filter up to r = 4.78 reaches the zero padding from
 * there at n = 20), 2^16 value points, 2^14 surface points, seed 1, 128x128 images for the
 * image error; the front's images 256x256 at the default view. */
rb_precision_options rb_precision_defaults(void);

/* The standard storage list of the defaults (nstorages entries into s). */
int rb_precision_default_storages(rb_storage *s);

/* Rows sizes outer, storages, then filters inner, into fp (after rb_precision_write_header);
 * then, with o->images, one PNG a front row: precision-FILTER-nN-STORAGE.png, every character
 * of the filter and storage specs other than [A-Za-z0-9._] written as '-'. */
int rb_precision_study(rb_cl *cl, const rb_filter *filters, int count,
                       const rb_precision_options *o, FILE *fp);

void rb_precision_write_header(FILE *fp);

#endif
