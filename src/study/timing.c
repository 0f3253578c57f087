#include "study/timing.h"

#include "common.h"
#include "io/csv.h"
#include "jobs/probe.h"
#include "jobs/resample.h"
#include "rng.h"
#include "study/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_RUNS 1000

enum { PROBE, RENDER, RESAMPLE };

static const struct {
    const char *name;
    int kind;
    int value_only, bound; /* the probe job's fields */
    int method;            /* the resample job's */
} jobs[] = {
    [RB_JOB_PROBE] = {"probe", PROBE, 0, RB_BOUND_NONE, 0},
    [RB_JOB_PROBE_VALUE] = {"probe-value", PROBE, 1, RB_BOUND_NONE, 0},
    [RB_JOB_RENDER] = {"render", RENDER, 0, RB_BOUND_NONE, 0},
    [RB_JOB_PROBE_LOADS] = {"probe-loads", PROBE, 1, RB_BOUND_LOADS, 0},
    [RB_JOB_PROBE_ARITHMETIC] = {"probe-arith", PROBE, 0, RB_BOUND_ARITHMETIC, 0},
    [RB_JOB_PROBE_VALUE_ARITHMETIC] = {"probe-value-arith", PROBE, 1, RB_BOUND_ARITHMETIC, 0},
    [RB_JOB_RESAMPLE] = {"resample", RESAMPLE, 0, RB_BOUND_NONE, RB_RESAMPLE_SEPARABLE},
    [RB_JOB_RESAMPLE_BRUTE_FORCE] = {"resample-brute", RESAMPLE, 0, RB_BOUND_NONE,
                                     RB_RESAMPLE_BRUTE_FORCE},
};

/* The resample job of the timings: the volume at RB_TIMING_RESAMPLE_SCALE. */
static rb_resample_job resample_job(const rb_reconstruction *r)
{
    const double s = RB_TIMING_RESAMPLE_SCALE;
    return (rb_resample_job){r, {s, s, s}, {0, 0, 0}, {0, 0, 0}};
}

rb_timing_options rb_timing_defaults(void)
{
    return (rb_timing_options){.job = RB_JOB_PROBE, .points = 1u << 20,
                               .camera = rb_camera_default(), .min_runs = 5, .target_ms = 2000,
                               .precision = 0.02, .max_runs = MAX_RUNS};
}

int rb_timing_job(const char *name, int *job)
{
    char allowed[256] = "";
    for (int i = 0; i < (int)RB_COUNT(jobs); i++) {
        if (strcmp(name, jobs[i].name) == 0) {
            *job = i;
            return RB_OK;
        }
        if (i) strncat(allowed, ", ", sizeof allowed - strlen(allowed) - 1);
        strncat(allowed, jobs[i].name, sizeof allowed - strlen(allowed) - 1);
    }
    rb_error("unknown job '%s' (allowed: %s)", name, allowed);
    return RB_ERR_INPUT;
}

const char *rb_timing_job_name(int job) { return jobs[job].name; }

int rb_timing_check(const rb_timing_options *opt, const rb_filter *f)
{
    if (opt->job == RB_JOB_RESAMPLE && rb_family_symmetry(f->family) == RB_SPHERICAL) {
        rb_error("%s is spherical: it has no separable resampling (time it with --job "
                 "resample-brute)", rb_family_name(f->family));
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* The job of one reconstruction set up on the device; its evaluations per run. */
static int prepare(rb_cl *cl, const rb_reconstruction *r, const rb_timing_options *opt,
                   const double *points, rb_cl_job *j, size_t *evaluations)
{
    int kind = jobs[opt->job].kind, m[3];
    if (kind == RENDER) {
        rb_render_job job = {r, r->volume->iso, opt->camera, 0};
        *evaluations = (size_t)opt->camera.width * opt->camera.height;
        return rb_render_prepare(cl, &job, j);
    }
    if (kind == RESAMPLE) {
        rb_resample_job job = resample_job(r);
        rb_resample_size(&job, r->volume->n, m);
        *evaluations = (size_t)m[0] * m[1] * m[2];
        return rb_resample_prepare(cl, &job, jobs[opt->job].method, j);
    }
    rb_probe_job job = {r, jobs[opt->job].value_only, jobs[opt->job].bound};
    *evaluations = opt->points;
    return rb_probe_prepare(cl, &job, points, opt->points, j);
}

/* The rounds' times of `count` jobs: ms[i * max + round]. */
typedef struct {
    rb_cl_job *jobs;
    int count, rounds, max;
    double *ms;
} rounds;

/* Whether every job's median is known to the precision: its 95 % interval within
 * +- precision of it (from 6 rounds, where the interval first reaches 95 %). */
static int precise_enough(const rounds *r, double precision, double *scratch)
{
    if (r->rounds < 6) return 0;
    for (int i = 0; i < r->count; i++) {
        memcpy(scratch, r->ms + (size_t)i * r->max, r->rounds * sizeof *scratch);
        rb_interval v = rb_median_interval(scratch, (size_t)r->rounds, 0.95);
        if (v.high - v.low > 2 * precision * v.median) return 0;
    }
    return 1;
}

/* One round: every job once, in an order shuffled by the generator (Fisher-Yates). */
static int run_round(rb_cl *cl, rounds *r, rb_rng *rng, int *order)
{
    for (int i = 0; i < r->count; i++) order[i] = i;
    for (int i = r->count - 1; i > 0; i--) {
        int k = (int)(rb_rng_uniform(rng, 0, 1) * (i + 1)), swap = order[i];
        if (k > i) k = i;
        order[i] = order[k];
        order[k] = swap;
    }
    for (int i = 0; i < r->count; i++) {
        const rb_cl_job *j = &r->jobs[order[i]];
        int st = rb_cl_run_once(cl, j->launches, j->nlaunches,
                                &r->ms[(size_t)order[i] * r->max + r->rounds]);
        if (st) return st;
    }
    r->rounds++;
    return RB_OK;
}

/* Job i's statistics from the rounds, its ratios to the reference's within each round. */
static void summarise(const rounds *r, int i, int reference, double *scratch, rb_timing *t)
{
    const double *mine = r->ms + (size_t)i * r->max, *ref = r->ms + (size_t)reference * r->max;
    memcpy(scratch, mine, r->rounds * sizeof *scratch);
    rb_interval v = rb_median_interval(scratch, (size_t)r->rounds, 0.95);
    t->runs = r->rounds;
    t->median_ms = v.median, t->ci_low_ms = v.low, t->ci_high_ms = v.high;
    t->min_ms = scratch[0], t->max_ms = scratch[r->rounds - 1];
    for (int k = 0; k < r->rounds; k++) scratch[k] = mine[k] / ref[k];
    v = rb_median_interval(scratch, (size_t)r->rounds, 0.95);
    t->relative = v.median, t->relative_low = v.low, t->relative_high = v.high;
}

static int measure_rounds(rb_cl *cl, rounds *r, int reference, const rb_timing_options *opt,
                          rb_timing *t)
{
    double *scratch = malloc(r->max * sizeof *scratch), warm_up;
    int *order = malloc(r->count * sizeof *order), st = RB_OK;
    rb_rng rng = {1};
    double budget = opt->budget_s > 0 ? opt->budget_s : r->count * opt->target_ms / 1000;
    if (!scratch || !order) st = rb_no_memory("the rounds");
    for (int i = 0; i < r->count && !st; i++) /* warm-up */
        st = rb_cl_run_once(cl, r->jobs[i].launches, r->jobs[i].nlaunches, &warm_up);
    double t0 = rb_seconds(), shown = t0;
    while (!st && r->rounds < r->max &&
           (r->rounds < opt->min_runs ||
            (rb_seconds() - t0 < budget && !precise_enough(r, opt->precision, scratch)))) {
        st = run_round(cl, r, &rng, order);
        if (rb_seconds() - shown >= 10) { /* progress on a long job */
            shown = rb_seconds();
            fprintf(stderr, "time: %d rounds, %.0f s of a %.0f s budget\n", r->rounds,
                    shown - t0, budget);
        }
    }
    fprintf(stderr, "time: %d rounds of %d filters in %.1f s\n", r->rounds, r->count,
            rb_seconds() - t0);
    for (int i = 0; i < r->count && !st; i++) summarise(r, i, reference, scratch, t + i);
    free(scratch);
    free(order);
    return st;
}

int rb_time_interleaved(rb_cl *cl, const rb_reconstruction *recons, int count, int reference,
                        const rb_timing_options *opt, rb_timing *t)
{
    rounds r = {calloc((size_t)count, sizeof(rb_cl_job)), count, 0,
                opt->max_runs < MAX_RUNS ? opt->max_runs : MAX_RUNS, NULL};
    double *points = jobs[opt->job].kind == PROBE ? rb_probe_random_points(opt->points, 1) : NULL;
    int st = r.jobs && (points || jobs[opt->job].kind != PROBE) ? RB_OK
                                                                 : rb_no_memory("the timed jobs");
    if (!st && !(r.ms = malloc((size_t)count * r.max * sizeof *r.ms))) st = rb_no_memory("the rounds");
    memset(t, 0, (size_t)count * sizeof *t);
    for (int i = 0; i < count && !st; i++) {
        char name[256];
        rb_reconstruction_name(&recons[i], name, sizeof name);
        fprintf(stderr, "time: setting up %s %d/%d: %s\n", rb_timing_job_name(opt->job), i + 1,
                count, name);
        st = prepare(cl, &recons[i], opt, points, &r.jobs[i], &t[i].evaluations);
    }
    if (!st) st = measure_rounds(cl, &r, reference, opt, t);
    for (int i = 0; r.jobs && i < count; i++) rb_cl_job_release(&r.jobs[i]);
    free(r.jobs);
    free(r.ms);
    free(points);
    return st;
}

void rb_timing_write_header(FILE *fp)
{
    fputs("filter,job,device,width,height,evaluations,runs,median_ms,min_ms,max_ms,ns_per_eval,"
          "ci_low_ms,ci_high_ms,rounds,reference,relative_cost,relative_ci_low,relative_ci_high\n",
          fp);
}

void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_filter *f, const rb_filter *reference,
                         const rb_timing_options *opt, const rb_timing *t)
{
    char spec[256], ref[256];
    char device[sizeof cl->device_name + sizeof cl->platform_name + sizeof cl->driver + 8];
    rb_filter_format(f, spec, sizeof spec);
    rb_filter_format(reference, ref, sizeof ref);
    snprintf(device, sizeof device, "%s (%s, %s)", cl->device_name, cl->platform_name, cl->driver);
    int render = opt->job == RB_JOB_RENDER;
    rb_csv_field(fp, spec);
    fprintf(fp, ",%s,", rb_timing_job_name(opt->job));
    rb_csv_field(fp, device);
    fprintf(fp, ",%d,%d,%zu,%d,", render ? opt->camera.width : (int)t->evaluations,
            render ? opt->camera.height : 1, t->evaluations, t->runs);
    const double v[] = {t->median_ms, t->min_ms, t->max_ms, t->median_ms * 1e6 / t->evaluations,
                        t->ci_low_ms, t->ci_high_ms};
    for (size_t i = 0; i < RB_COUNT(v); i++) {
        if (i) fputc(',', fp);
        rb_csv_number(fp, v[i]);
    }
    fprintf(fp, ",%d,", t->runs);
    rb_csv_field(fp, ref);
    const double relative[] = {t->relative, t->relative_low, t->relative_high};
    for (size_t i = 0; i < RB_COUNT(relative); i++) {
        fputc(',', fp);
        rb_csv_number(fp, relative[i]);
    }
    fputc('\n', fp);
}
