/* Cost of a filter (SPEC §7): kernel time from OpenCL profiling events, clpeak-style — a
 * warm-up, then runs (at least 5) until they fill a target time — for the
 * probe job and the render job, as ns per evaluation; timings.csv (SPEC §8). */
#ifndef RB_TIMING_H
#define RB_TIMING_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "jobs/reconstruction.h"
#include "jobs/render.h"

#include <stdio.h>

/* The jobs, in the order of the job table in timing.c: the probe (value and gradient, or
 * value), the render, the probe's bound kernels (loads only; arithmetic only, of each), and
 * resampling (separable, brute force). */
enum {
    RB_JOB_PROBE,
    RB_JOB_PROBE_VALUE,
    RB_JOB_RENDER,
    RB_JOB_PROBE_LOADS,
    RB_JOB_PROBE_ARITHMETIC,
    RB_JOB_PROBE_VALUE_ARITHMETIC,
    RB_JOB_RESAMPLE,
    RB_JOB_RESAMPLE_BRUTE_FORCE
};

/* The resample jobs resample the volume at this scale on every axis (40^3 -> 79^3). */
#define RB_TIMING_RESAMPLE_SCALE 2

typedef struct {
    int job;            /* RB_JOB_* */
    size_t points;      /* probe jobs: seeded random points in [-1,1]^3 */
    rb_camera camera;   /* render job */
    int min_runs;       /* at least this many timed runs (5) */
    double target_ms;   /* and more until their total reaches this */
    int max_runs;
} rb_timing_options;

rb_timing_options rb_timing_defaults(void);

typedef struct {
    int runs;
    double median_ms, min_ms, max_ms;
    size_t evaluations; /* points, rays (pixels) for the render, output samples to resample */
} rb_timing;

/* Parses a job name of the table ("probe", "render", ...). */
int rb_timing_job(const char *name, int *job);
const char *rb_timing_job_name(int job);

/* Whether the job can time the filter (the separable resample job refuses a spherical one,
 * with a message): RB_OK or RB_ERR_INPUT. */
int rb_timing_check(const rb_timing_options *opt, const rb_filter *f);

/* Times the job of one reconstruction (of a loaded volume). */
int rb_time_reconstruction(rb_cl *cl, const rb_reconstruction *r, const rb_timing_options *opt,
                           rb_timing *t);

void rb_timing_write_header(FILE *fp);
void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_filter *f,
                         const rb_timing_options *opt, const rb_timing *t);

#endif
