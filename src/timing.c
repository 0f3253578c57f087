#include "timing.h"

#include "common.h"
#include "csv.h"
#include "probe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_RUNS 1000

static const struct {
    const char *name;
    int value_only, bound; /* the probe job's fields (not for the render) */
} jobs[] = {
    [RB_JOB_PROBE] = {"probe", 0, RB_BOUND_NONE},
    [RB_JOB_PROBE_VALUE] = {"probe-value", 1, RB_BOUND_NONE},
    [RB_JOB_RENDER] = {"render", 0, RB_BOUND_NONE},
    [RB_JOB_PROBE_LOADS] = {"probe-loads", 1, RB_BOUND_LOADS},
    [RB_JOB_PROBE_ARITHMETIC] = {"probe-arith", 0, RB_BOUND_ARITHMETIC},
    [RB_JOB_PROBE_VALUE_ARITHMETIC] = {"probe-value-arith", 1, RB_BOUND_ARITHMETIC},
};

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
    const rb_volume *v;
    const rb_filter *f;
    const rb_timing_options *opt;
    const double *points;
    void *out;
} job_ctx;

/* One warm-up and the timed runs of the job. */
static int run_job(const job_ctx *j, rb_runs *runs, double *ms)
{
    if (j->opt->job == RB_JOB_RENDER) {
        rb_render_job job = {j->v, j->f, RB_EDGE_ZERO, j->v->iso, j->opt->camera, 0};
        return rb_render(j->cl, &job, j->out, runs, ms);
    }
    rb_probe_job job = {j->v, j->f, RB_EDGE_ZERO, jobs[j->opt->job].value_only,
                        jobs[j->opt->job].bound};
    return rb_probe_device(j->cl, &job, j->points, j->opt->points, j->out, runs, ms);
}


/* A warm-up, then at least min_runs runs, more until they fill the target. */
static int measure(const job_ctx *j, rb_timing *t)
{
    const rb_timing_options *o = j->opt;
    rb_runs runs = {o->min_runs, o->max_runs < MAX_RUNS ? o->max_runs : MAX_RUNS, o->target_ms, 0};
    double *ms = malloc(MAX_RUNS * sizeof *ms);
    int st = ms ? run_job(j, &runs, ms) : RB_ERR_RUNTIME;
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

int rb_time_filter(rb_cl *cl, const rb_volume *v, const rb_filter *f,
                   const rb_timing_options *opt, rb_timing *t)
{
    int render = opt->job == RB_JOB_RENDER;
    size_t n = render ? (size_t)opt->camera.width * opt->camera.height : opt->points;
    size_t bytes = render ? n * sizeof(rb_pixel) : n * 4 * sizeof(float);
    job_ctx j = {cl, v, f, opt, NULL, malloc(bytes)};
    int st = RB_OK;
    memset(t, 0, sizeof *t);
    t->evaluations = n;
    if (!render) j.points = rb_probe_random_points(n, 1);
    if (!j.out || (!render && !j.points)) {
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
