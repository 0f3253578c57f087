/* Filter quality metrics (paper §5, SPEC §4): smoothing and postaliasing from the in-band
 * energy summed on the device over a Gauss–Legendre grid of the Nyquist cube, total energy and
 * overshoot from space-domain quadrature on the host, and the sample-frequency ripple. A
 * lattice family's (SPEC §17): S and P over its lattice's Nyquist region by the same device sum,
 * E from its spline's autocorrelation, O from its marginal, the order; P_w and the ripples
 * NAN. */
#ifndef RB_METRICS_H
#define RB_METRICS_H

#include "device/cl.h"
#include "catalogue/catalogue.h"

#include <stdio.h>

typedef struct {
    double smoothing;    /* S = 1 - in-band energy */
    double postaliasing; /* P = E - in-band energy */
    double ripple_postaliasing; /* P_w: |h^|^2 weighted near the lattice points k != 0 */
    double overshoot;    /* O = max step response - 1 */
    double energy;       /* E = int h^2 over R^3 */
    double inband;       /* int over R_N of |h^|^2 */
    double ripple[3];    /* |h^| at (1,0,0), (1,1,0), (1,1,1) */
    double order;        /* approximation order L from the transform (NAN: none found) */
    int places;          /* decimal places S, P and the ripples hold (RB_METRICS_PLACES...) */
} rb_metrics;

/* The decimal places metrics.csv prints a metric to, no digit beyond what its computation
 * holds (issue 26). In double, S and P agree within 1e-13 with closed forms and, over the
 * catalogue, modern and named sweeps, with an independent quadrature within its own 6e-13
 * (tests/test_metrics.c); O and P_w move by under 1e-14 on finer quadratures; the ripples
 * |h^| are good to 1e-15: 12 places. In float (a device without cl_khr_fp64, or --fp32), the
 * device's S, P and ripples are within 5e-6 of double: 5 places (P_w and O stay the host's). */
#define RB_METRICS_PLACES 12
#define RB_METRICS_FLOAT_PLACES 5

typedef struct {
    rb_cl *cl;
    int grid; /* 1D frequency nodes per half axis, 0: by radius; a lattice family's points an
                 axis of each tetrahedron of its Nyquist region (at most 32), 0: 16 */
    int fp64; /* -1: double where the device has cl_khr_fp64; 0: float (compensated sums) */
} rb_metrics_ctx;

void rb_metrics_init(rb_metrics_ctx *ctx, rb_cl *cl);

/* All metrics of one filter. */
int rb_metrics_compute(rb_metrics_ctx *ctx, const rb_filter *f, rb_metrics *m);

/* The approximation order (SPEC §15, Strang-Fix) from the transform: the largest L with
 * h^(f) - 1 = O(|f|^L) at 0 and h^(k + f) = O(|f|^L) at the lattice points k != 0 along an axis
 * (k = 1..3; there the error the geometric mean of both sides, |h^(k + f)| and |h^(k - f)|),
 * each exponent the slope of log |error| between f and f/2, halving f from 0.1 while the
 * error stays above rounding, rounded to a whole number. NAN where every error is
 * at rounding already (no finite order seen). A lattice family: the same at the 27 dual
 * lattice points of coordinates -1, 0, 1 in the dual basis, along a direction in no knot plane. */
double rb_metrics_order(const rb_filter *f);

/* Ripple-weighted postaliasing (the paper's §8.1: a postaliasing metric more sensitive to
 * the frequencies that produce the most objectionable artifacts, sample-frequency ripple):
 * P_w = sum over lattice points k != 0 with |k_x|, |k_y|, |k_z| <= reach of
 * int g(f - k) |h^(f)|^2 df, g the normalised 3D Gaussian of deviation RB_RIPPLE_SIGMA
 * cycles per sample. Leakage spread evenly over a cell counts as in P; leakage at and near the
 * lattice points counts 1 / (2 pi sigma^2)^(3/2) = 63 times more. */
#define RB_RIPPLE_SIGMA 0.1
#define RB_RIPPLE_REACH 8
double rb_metrics_ripple_postaliasing(const rb_filter *f, int reach);

/* Whether a value rounds to the printed number (to its printed decimals). */
int rb_agrees_with_printed(double value, const char *printed);

/* The cubic (B, C) whose smoothing and postaliasing equal (s, p), by Newton's method from
 * (B, C) (in and out); RB_ERR_RUNTIME if it does not converge inside [0, 1]^2. */
int rb_metrics_match_cubic(rb_metrics_ctx *ctx, double s, double p, double *B, double *C);

/* metrics.csv (SPEC §8): header and one row, each metric to the places it holds. */
void rb_metrics_write_header(FILE *fp);
void rb_metrics_write_row(FILE *fp, const rb_filter *f, const char *sweep, const rb_metrics *m);

#endif
