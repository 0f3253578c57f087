#include "study/timing.h"

#include "common.h"
#include "io/csv.h"
#include "jobs/probe.h"
#include "jobs/resample.h"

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
    return (rb_timing_options){RB_JOB_PROBE, 1u << 20, rb_camera_default(), 5, 2000, MAX_RUNS};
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

typedef struct {
    rb_cl *cl;
    const rb_reconstruction *r;
    const rb_timing_options *opt;
    const double *points;
    void *out;
} job_ctx;

/* One warm-up and the timed runs of the job. */
static int run_job(const job_ctx *j, rb_runs *runs, double *ms)
{
    if (jobs[j->opt->job].kind == RENDER) {
        rb_render_job job = {j->r, j->r->volume->iso, j->opt->camera, 0};
        return rb_render(j->cl, &job, j->out, runs, ms);
    }
    if (jobs[j->opt->job].kind == RESAMPLE) {
        rb_resample_job job = resample_job(j->r);
        return rb_resample(j->cl, &job, jobs[j->opt->job].method, j->out, runs, ms);
    }
    rb_probe_job job = {j->r, jobs[j->opt->job].value_only, jobs[j->opt->job].bound};
    return rb_probe_device(j->cl, &job, j->points, j->opt->points, j->out, runs, ms);
}


/* A warm-up, then at least min_runs runs, more until they fill the target. */
static int measure(const job_ctx *j, rb_timing *t)
{
    const rb_timing_options *o = j->opt;
    rb_runs runs = {o->min_runs, o->max_runs < MAX_RUNS ? o->max_runs : MAX_RUNS, o->target_ms, 0};
    double *ms = malloc(MAX_RUNS * sizeof *ms);
    int st = ms ? run_job(j, &runs, ms) : rb_no_memory("the run times");
    if (st == RB_OK) {
        t->runs = runs.done;
        rb_sort_doubles(ms, (size_t)t->runs);
        t->median_ms = rb_median_of_sorted(ms, (size_t)t->runs);
        t->min_ms = ms[0];
        t->max_ms = ms[t->runs - 1];
    }
    free(ms);
    return st;
}

int rb_timing_check(const rb_timing_options *opt, const rb_filter *f)
{
    if (opt->job == RB_JOB_RESAMPLE && rb_family_symmetry(f->family) == RB_SPHERICAL) {
        rb_error("%s is spherical: it has no separable resampling (time it with --job "
                 "resample-brute)", rb_family_name(f->family));
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int rb_time_reconstruction(rb_cl *cl, const rb_reconstruction *r, const rb_timing_options *opt,
                           rb_timing *t)
{
    int kind = jobs[opt->job].kind, m[3];
    rb_resample_job resample = resample_job(r);
    rb_resample_size(&resample, r->volume->n, m);
    size_t n = kind == RENDER   ? (size_t)opt->camera.width * opt->camera.height
               : kind == PROBE ? opt->points
                               : (size_t)m[0] * m[1] * m[2];
    size_t bytes = kind == RENDER ? n * sizeof(rb_pixel) : n * 4 * sizeof(float);
    job_ctx j = {cl, r, opt, NULL, malloc(bytes)};
    int st = RB_OK;
    memset(t, 0, sizeof *t);
    t->evaluations = n;
    if (kind == PROBE) j.points = rb_probe_random_points(n, 1);
    if (!j.out || (kind == PROBE && !j.points)) {
        rb_error("out of memory for the %s job", rb_timing_job_name(opt->job));
        st = RB_ERR_RUNTIME;
    }
    if (st == RB_OK) st = measure(&j, t);
    free((void *)j.points);
    free(j.out);
    return st;
}

void rb_timing_write_header(FILE *fp)
{
    fputs("filter,job,device,width,height,evaluations,runs,median_ms,min_ms,max_ms,ns_per_eval\n",
          fp);
}

void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_filter *f,
                         const rb_timing_options *opt, const rb_timing *t)
{
    char spec[256], device[sizeof cl->device_name + sizeof cl->platform_name + sizeof cl->driver + 8];
    rb_filter_format(f, spec, sizeof spec);
    snprintf(device, sizeof device, "%s (%s, %s)", cl->device_name, cl->platform_name, cl->driver);
    int render = opt->job == RB_JOB_RENDER;
    rb_csv_field(fp, spec);
    fprintf(fp, ",%s,", rb_timing_job_name(opt->job));
    rb_csv_field(fp, device);
    fprintf(fp, ",%d,%d,%zu,%d,", render ? opt->camera.width : (int)t->evaluations,
            render ? opt->camera.height : 1, t->evaluations, t->runs);
    const double v[] = {t->median_ms, t->min_ms, t->max_ms, t->median_ms * 1e6 / t->evaluations};
    for (size_t i = 0; i < RB_COUNT(v); i++) {
        if (i) fputc(',', fp);
        rb_csv_number(fp, v[i]);
    }
    fputc('\n', fp);
}
