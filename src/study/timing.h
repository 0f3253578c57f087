/* Cost of filters (SPEC §7, issue 15): kernel time from OpenCL profiling events, every filter
 * of a job timed in the same interleaved rounds, with the median's interval and the cost
 * relative to a reference filter, as ns per evaluation; timings.csv (SPEC §8). */
#ifndef RB_TIMING_H
#define RB_TIMING_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "jobs/reconstruction.h"
#include "jobs/render.h"
#include "study/baseline.h"

#include <stdio.h>

/* The jobs, in the order of the job table in timing.c: the probe (value and gradient, or
 * value), the render, the probe's bound kernels (loads only; arithmetic only, of each),
 * resampling (separable, brute force), the machine's peaks (FMA rate, random-load rate,
 * streaming bandwidth), which time the device rather than a filter, and the probe and the
 * render with the gradient by central or lattice differences (issue 16), and with the samples
 * stored u16 or u8 and read so by the device (issue 17). */
enum {
    RB_JOB_PROBE,
    RB_JOB_PROBE_VALUE,
    RB_JOB_RENDER,
    RB_JOB_PROBE_LOADS,
    RB_JOB_PROBE_ARITHMETIC,
    RB_JOB_PROBE_VALUE_ARITHMETIC,
    RB_JOB_RESAMPLE,
    RB_JOB_RESAMPLE_BRUTE_FORCE,
    RB_JOB_PEAK_FLOPS,
    RB_JOB_PEAK_GATHER,
    RB_JOB_PEAK_BANDWIDTH,
    RB_JOB_PROBE_CENTRAL,
    RB_JOB_PROBE_LATTICE,
    RB_JOB_RENDER_CENTRAL,
    RB_JOB_RENDER_LATTICE,
    RB_JOB_PROBE_U16,
    RB_JOB_PROBE_U8,
    RB_JOB_RENDER_U16,
    RB_JOB_RENDER_U8,
    RB_JOB_PROBE_GENERAL,
    RB_JOB_PROBE_VALUE_GENERAL,
    RB_JOB_PEAK_LOAD_CACHED,
    RB_JOB_PROBE_VALUE_LOADS
};

/* The resample jobs resample the volume at this scale on every axis (40^3 -> 79^3). */
#define RB_TIMING_RESAMPLE_SCALE 2

typedef struct {
    size_t points;      /* probe jobs: seeded random points in [-1,1]^3 */
    rb_camera camera;   /* render job */
    int min_runs;       /* at least this many rounds (5), or min(this, 3) once the budget is spent */
    double target_ms;   /* time per timed entry that sets the default budget (2000) */
    double budget_s;    /* rounds end once this is spent, counted from the set-up's start
                         * (after min_runs rounds); 0: entries x target_ms */
    double precision;   /* or once every median is known to +- this (0.02; from 6 rounds) */
    int max_runs;       /* and at the most this many rounds */
    size_t volume_samples; /* peak-gather: its array has at least as many floats (64000) */
    const char *series;    /* the rows' series: which run of rounds they share ("1") */
} rb_timing_options;

rb_timing_options rb_timing_defaults(void);

/* One entry's cost from the rounds: per-run times, their median with its 95 %
 * distribution-free interval, its cost relative to the reference filter's kernel of the same
 * job timed in the same rounds, and for a baseline its time over the kernel's of the same
 * filter and job (how many times faster the kernel is): medians of the per-round ratios, with
 * their intervals (NaN where there is none). */
typedef struct {
    int runs;               /* rounds: one run of this entry each */
    double median_ms, min_ms, max_ms;
    double ci_low_ms, ci_high_ms;
    double ci_level;        /* the interval's coverage (0.95 or more; less below 6 rounds) */
    double relative, relative_low, relative_high;
    double versus_kernel, versus_kernel_low, versus_kernel_high;
    double evaluations;     /* points, rays (pixels), output samples; a peak's operations */
} rb_timing;

/* What a round runs: a job of a reconstruction on the device (baseline NULL), the same probe
 * job in implementation `implementation` of a baseline, or a peak job (recon NULL). */
typedef struct {
    int job;                        /* RB_JOB_* */
    const rb_reconstruction *recon;
    rb_baseline *baseline;
    int implementation;
    rb_timing t;                    /* the result */
    int declined;                   /* the baseline declined it: not timed */
} rb_timed;

/* Parses a job name of the table ("probe", "render", ...). */
int rb_timing_job(const char *name, int *job);
const char *rb_timing_job_name(int job);
/* Whether a job times the device alone (a peak), or probes (what baselines can do). */
int rb_timing_job_is_peak(int job);
int rb_timing_job_is_render(int job);
int rb_timing_job_is_probe(int job);

/* Whether the job can time the filter (the separable resample job refuses a spherical one,
 * with a message): RB_OK or RB_ERR_INPUT. */
int rb_timing_check(int job, const rb_filter *f);

/* Times the entries in interleaved rounds (issue 15): every entry set up first (a baseline may
 * decline one), a warm-up run each, then rounds that run each once in an order shuffled per
 * round by a seeded generator, until every median is known to the precision (after at least 6
 * and min_runs rounds), the budget is spent (counted from the set-up's start, so that it bounds
 * the whole job's time: once it is spent, no round starts after min(min_runs, 3)), or max_runs
 * rounds have run. Ratios to the
 * reference's kernel entry of the same job, and a baseline's to the kernel of its filter,
 * taken within a round, cancel what slows a whole round. Progress on stderr. */
int rb_time_interleaved(rb_cl *cl, rb_timed *entries, int count,
                        const rb_reconstruction *reference, const rb_timing_options *opt);

/* A job set up on the device (j, as its module's rb_*_prepare makes it) timed as --repeat
 * does: the rounds of one entry, a warm-up run, then exactly `runs` rounds (1 to 1000), each
 * rb_cl_run_once over j's launches; t holds their statistics (no reference, no baseline), with
 * `evaluations` a run. What the last run computed stays in j's result. Nothing on stderr. */
int rb_time_repeat(rb_cl *cl, rb_cl_job *j, int runs, double evaluations, rb_timing *t);

/* timings.csv (SPEC §8, issue 15's columns after the first ones). */
void rb_timing_write_header(FILE *fp);
void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_timed *e,
                         const rb_reconstruction *reference, const rb_timing_options *opt);

#endif
