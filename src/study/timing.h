/* Cost of filters (SPEC §7, issue 15): kernel time from OpenCL profiling events, every filter
 * of a job timed in the same interleaved rounds, with the median's interval and the cost
 * relative to a reference filter, as ns per evaluation; timings.csv (SPEC §8). */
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
    int min_runs;       /* at least this many rounds (5) */
    double target_ms;   /* time per filter that sets the default budget (2000) */
    double budget_s;    /* rounds end once this is spent; 0: filters x target_ms */
    double precision;   /* or once every median is known to +- this (0.02; from 6 rounds) */
    int max_runs;       /* and at the most this many rounds */
} rb_timing_options;

rb_timing_options rb_timing_defaults(void);

/* One filter's cost from the rounds: per-run kernel times, their median with its 95 %
 * distribution-free interval, and its cost relative to the reference filter timed in the same
 * rounds (the median of the per-round ratios, with its interval). */
typedef struct {
    int runs;               /* rounds: one run of this filter each */
    double median_ms, min_ms, max_ms;
    double ci_low_ms, ci_high_ms;
    double relative, relative_low, relative_high;
    size_t evaluations;     /* points, rays (pixels) for the render, output samples to resample */
} rb_timing;

/* Parses a job name of the table ("probe", "render", ...). */
int rb_timing_job(const char *name, int *job);
const char *rb_timing_job_name(int job);

/* Whether the job can time the filter (the separable resample job refuses a spherical one,
 * with a message): RB_OK or RB_ERR_INPUT. */
int rb_timing_check(const rb_timing_options *opt, const rb_filter *f);

/* Times the job of every reconstruction (of loaded volumes) in interleaved rounds (issue 15):
 * every job set up first, a warm-up run each, then rounds that run each job once in an order
 * shuffled per round by a seeded generator, until every median is known to the precision
 * (after at least 6 and min_runs rounds), the budget is spent, or max_runs rounds have run.
 * Ratios to recons[reference], taken within a round, cancel what slows a whole round.
 * Progress on stderr. t: count entries. */
int rb_time_interleaved(rb_cl *cl, const rb_reconstruction *recons, int count, int reference,
                        const rb_timing_options *opt, rb_timing *t);

/* timings.csv (SPEC §8, issue 15's columns after the first ones). */
void rb_timing_write_header(FILE *fp);
void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_filter *f, const rb_filter *reference,
                         const rb_timing_options *opt, const rb_timing *t);

#endif
