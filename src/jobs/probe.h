/* The point probe (SPEC §9): value and exact gradient of a reconstruction, or of the analytic
 * signal (`exact`), at arbitrary world points, on the device; and the host reference. */
#ifndef RB_PROBE_H
#define RB_PROBE_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "kernels/reconstruct.h"
#include "jobs/reconstruction.h"

#include <stddef.h>
#include <stdio.h>

/* The machine's limits for the probe (issue 8, SPEC §11): kernels doing only the
 * reconstruction's loads (summed: one float per point) or only its arithmetic (samples made
 * from addresses, nothing loaded); RB_BOUND_ROW_LOADS: the loads of the value alone, which on
 * padded samples loads each x row of a point's taps as one vector (rb_points_value_rows). */
enum { RB_BOUND_NONE, RB_BOUND_LOADS, RB_BOUND_ARITHMETIC, RB_BOUND_ROW_LOADS };

typedef struct {
    const rb_reconstruction *recon; /* or the exact signal of its volume */
    int value_only; /* 1: values only, one float per point (not for exact) */
    int bound;      /* RB_BOUND_*: a bound kernel instead (not for exact) */
    int general;    /* 1: each tap weighed by the family's profile, not by its tap polynomials
                       (their best-known form): what that form saves */
} rb_probe_job;

/* Evaluates the job at count points (x, y, z world coordinates), writing value, grad_x,
 * grad_y, grad_z (world units) per point into out (or only the value, value_only): prepared,
 * run once and read. */
int rb_probe_device(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                    float *out);

/* The job set up on the device for count points, to run again and again (rb_cl_run_once over
 * j's launches; j's result holds what rb_probe_read reads). count 0: an empty job. */
int rb_probe_prepare(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                     rb_cl_job *j);

/* What the last run of j (prepared for the job at count points) left, into out as
 * rb_probe_device writes it. */
int rb_probe_read(rb_cl *cl, const rb_probe_job *job, const rb_cl_job *j, size_t count,
                  float *out);

/* The same in double precision on the host, through the same shared formulas (value and
 * gradient). */
void rb_probe_host(const rb_probe_job *job, const double *xyz, size_t count, double *out);

/* Writes the probe CSV: header x,y,z,value,grad_x,grad_y,grad_z, one row a point. */
void rb_probe_write(FILE *fp, const double *xyz, size_t count, const float *out);

/* The least a point of the probe of a kernel filter (rb_filter_kernel) must do, counted from
 * its formulas (issue 15), in the order of the timings' columns. */
typedef struct {
    double loads;      /* one 4-byte sample a tap: N^3 of N taps an axis */
    double rows;       /* rows of N taps contiguous along x, N^2: a fresh cache line each */
    double bytes;      /* streamed: the coordinates in (3 floats) and the results out (1 or 4) */
    double operations; /* floating-point ones (an FMA 1), below */
} rb_probe_counts;

/* The counts of a probe point (rb_probe_counts). Separable: 3N weights (the family's tap_operations), then the
 * contraction of the N^3 samples along x, y and z, which carries the value and each derivative
 * taken so far: N^3 + N^2 + N for the value, 2N^3 + 3N^2 + 4N with the gradient. Spherical
 * and lattice families (whose taps are every coset's cube): per tap of the cube (the kernels read whole rows; the ball holds about pi/6 of them, so these
 * are the kernels' counts, not the least) its weight with the distance and 1 FMA for the value,
 * 4 with the gradient. */
rb_probe_counts rb_probe_operations(const rb_filter *kernel, int value_only);

/* count seeded random points, uniform in the volume's world box [-1, 1]^3. */
double *rb_probe_random_points(size_t count, unsigned long long seed);

#endif
