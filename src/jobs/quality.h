/* How far a reconstruction is from the signal it came from (SPEC §7): value error over seeded
 * points of an interior box, gradient angle error on the true isosurface, and the image error
 * of its render against the analytic render. */
#ifndef RB_QUALITY_H
#define RB_QUALITY_H

#include "catalogue/storage.h"
#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "jobs/render.h"
#include "catalogue/volume.h"

#include <stdio.h>

typedef struct {
    double box;            /* interior box |x|,|y|,|z| <= box */
    size_t value_points;   /* seeded uniform points in the box */
    size_t surface_points; /* seeded points on the true isosurface in the box */
    unsigned long long seed;
    rb_camera camera;      /* for the image error */
    int gradient_errors;   /* 1: also |reconstructed - true gradient| at the value points */
} rb_quality_options;

/* 2^20 value points, 2^16 surface points, box 0.7, seed 1, a 256x256 default view, no
 * gradient errors at the value points. */
rb_quality_options rb_quality_defaults(void);

typedef struct {
    double rms_error, max_error;         /* value, against the analytic signal */
    double grad_rms_error;               /* world units, at the value points (gradient_errors) */
    double angle_mean_deg, angle_p95_deg; /* gradient direction on the true isosurface */
    double image_rms;                    /* grey levels, over pixels whose true hit is inside */
    double mask_mismatch;                /* fraction of those pixels hit differently */
} rb_quality;

/* The shared reference: points, truth, and the analytic render with its mask. */
typedef struct {
    rb_cl *cl;
    const rb_volume *volume; /* ml, loaded */
    rb_quality_options opt;
    double *points, *truth;       /* value points and the signal there */
    double *truth_gradient;       /* and its gradient there (gradient_errors only) */
    double *surface, *normals;    /* surface points and the true gradient there */
    size_t nsurface;
    rb_pixel *exact;              /* the analytic render */
    unsigned char *exact_grey, *mask; /* mask: the true hit lies in the box */
} rb_quality_ctx;

/* Up to count seeded points on the true isosurface of v (its analytic signal, at v->iso) in
 * |x|,|y|,|z| <= box, by Newton steps from uniform points, into xyz; how many. */
size_t rb_isosurface_points(const rb_volume *v, double box, size_t count, unsigned long long seed,
                            double *xyz);

/* The angles between the reconstructed gradients of n probe rows (value, gradient: 4 floats) and
 * the true ones (normals, 3 doubles each), into angle (n doubles; sorted where they have a
 * direction): their mean and 95th
 * percentile in degrees, a zero gradient counting 180; both NAN where every reconstructed
 * gradient is zero (no direction to measure) or n is 0. */
void rb_gradient_angles(const float *out, const double *normals, size_t n, double *angle,
                        double *mean, double *p95);

/* Builds the reference; RB_ERR_INPUT unless the volume has an analytic signal with a
 * gradient (ml). */
int rb_quality_init(rb_quality_ctx *ctx, rb_cl *cl, const rb_volume *v,
                    const rb_quality_options *opt);
void rb_quality_release(rb_quality_ctx *ctx);

/* The measures of one reconstruction of the context's volume with the zero edge (the exact
 * signal: all zero by construction). */
int rb_quality_measure(rb_quality_ctx *ctx, const rb_reconstruction *r, rb_quality *q);

/* quality.csv (SPEC §8). */
void rb_quality_write_header(FILE *fp);
void rb_quality_write_row(FILE *fp, const rb_filter *f, const rb_volume *v, int gradient,
                          const rb_storage *storage, double bits, const rb_quality *q);

#endif
