#include "study/timing.h"

#include "catalogue/storage.h"
#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "jobs/peak.h"
#include "jobs/probe.h"
#include "jobs/resample.h"
#include "rng.h"
#include "study/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_RUNS 1000
/* The fewest rounds once the budget is spent before --runs of them have run: the fewest whose
 * median is not one run's or the mean of two. */
#define FEWEST_RUNS 3

enum { PROBE, RENDER, RESAMPLE, PEAK };

static const struct {
    const char *name;
    int kind;
    int value_only, bound; /* the probe job's fields */
    int method;            /* the resample job's; the peak job's microkernel */
    int gradient;          /* the probe's and render's gradient mode (RB_GRADIENT_*) */
    int stored;            /* 0, or the bits of the u16/u8 samples the device reads */
    int general;           /* the probe's taps by the profile, not their polynomials */
} jobs[] = {
    [RB_JOB_PROBE] = {"probe", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_VALUE] = {"probe-value", PROBE, 1, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_RENDER] = {"render", RENDER, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_LOADS] = {"probe-loads", PROBE, 1, RB_BOUND_LOADS, 0, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_ARITHMETIC] = {"probe-arith", PROBE, 0, RB_BOUND_ARITHMETIC, 0,
                                 RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_VALUE_ARITHMETIC] = {"probe-value-arith", PROBE, 1, RB_BOUND_ARITHMETIC, 0,
                                       RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_RESAMPLE] = {"resample", RESAMPLE, 0, RB_BOUND_NONE, RB_RESAMPLE_SEPARABLE,
                         RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_RESAMPLE_BRUTE_FORCE] = {"resample-brute", RESAMPLE, 0, RB_BOUND_NONE,
                                     RB_RESAMPLE_BRUTE_FORCE, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PEAK_FLOPS] = {"peak-flops", PEAK, 0, RB_BOUND_NONE, RB_PEAK_FLOPS,
                           RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PEAK_GATHER] = {"peak-gather", PEAK, 0, RB_BOUND_NONE, RB_PEAK_GATHER,
                            RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PEAK_BANDWIDTH] = {"peak-bandwidth", PEAK, 0, RB_BOUND_NONE, RB_PEAK_BANDWIDTH,
                               RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_CENTRAL] = {"probe-central", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_CENTRAL, 0, 0},
    [RB_JOB_PROBE_LATTICE] = {"probe-lattice", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_LATTICE, 0, 0},
    [RB_JOB_RENDER_CENTRAL] = {"render-central", RENDER, 0, RB_BOUND_NONE, 0, RB_GRADIENT_CENTRAL, 0, 0},
    [RB_JOB_RENDER_LATTICE] = {"render-lattice", RENDER, 0, RB_BOUND_NONE, 0, RB_GRADIENT_LATTICE, 0, 0},
    /* the samples u16 or u8 stored (storage applied to a copy of the volume) and read as such */
    [RB_JOB_PROBE_U16] = {"probe-u16", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 16, 0},
    [RB_JOB_PROBE_U8] = {"probe-u8", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 8, 0},
    [RB_JOB_RENDER_U16] = {"render-u16", RENDER, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 16, 0},
    [RB_JOB_RENDER_U8] = {"render-u8", RENDER, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 8, 0},
    [RB_JOB_PROBE_GENERAL] = {"probe-general", PROBE, 0, RB_BOUND_NONE, 0, RB_GRADIENT_EXACT, 0, 1},
    [RB_JOB_PROBE_VALUE_GENERAL] = {"probe-value-general", PROBE, 1, RB_BOUND_NONE, 0,
                                    RB_GRADIENT_EXACT, 0, 1},
    [RB_JOB_PEAK_LOAD_CACHED] = {"peak-load-cached", PEAK, 0, RB_BOUND_NONE,
                                 RB_PEAK_LOAD_CACHED, RB_GRADIENT_EXACT, 0, 0},
    [RB_JOB_PROBE_VALUE_LOADS] = {"probe-value-loads", PROBE, 1, RB_BOUND_ROW_LOADS, 0,
                                  RB_GRADIENT_EXACT, 0, 0},
};

/* The resample job of the timings: the volume at RB_TIMING_RESAMPLE_SCALE. */
static rb_resample_job resample_job(const rb_reconstruction *r)
{
    const double s = RB_TIMING_RESAMPLE_SCALE;
    return (rb_resample_job){r, {s, s, s}, {0, 0, 0}, {0, 0, 0}};
}

rb_timing_options rb_timing_defaults(void)
{
    return (rb_timing_options){.points = 1u << 20,
                               .camera = rb_camera_default(), .min_runs = 5, .target_ms = 2000,
                               .precision = 0.02, .max_runs = MAX_RUNS,
                               .volume_samples = 64000, .series = "1"};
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
int rb_timing_job_is_peak(int job) { return jobs[job].kind == PEAK; }
int rb_timing_job_is_render(int job) { return jobs[job].kind == RENDER; }
/* the probe jobs a baseline is asked to run: those of the exact gradient */
int rb_timing_job_is_probe(int job)
{
    return jobs[job].kind == PROBE && !jobs[job].bound && !jobs[job].gradient &&
           !jobs[job].stored && !jobs[job].general;
}

int rb_timing_check(int job, const rb_filter *f)
{
    if (job == RB_JOB_RESAMPLE && rb_family_symmetry(f->family) == RB_SPHERICAL) {
        rb_error("%s is spherical: it has no separable resampling (time it with --job "
                 "resample-brute)", rb_family_name(f->family));
        return RB_ERR_INPUT;
    }
    if (jobs[job].stored && (rb_filter_prefiltered(f) || rb_filter_texture(f))) {
        char spec[256];
        rb_filter_format(f, spec, sizeof spec);
        rb_error("--job %s with '%s': the device reads stored integers only as a filter's own "
                 "samples (not prefiltered coefficients, not through the texture unit)",
                 jobs[job].name, spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static int prepare_job(rb_cl *cl, rb_timed *e, const rb_reconstruction *r,
                       const rb_timing_options *opt, const double *points, rb_cl_job *j);

/* A device entry set up (its evaluations per run): the job of its reconstruction, or a peak;
 * a job of another gradient mode, or of stored samples, on a reconstruction of its own (of a
 * copy of the volume stored so), made for the upload. */
static int prepare_device(rb_cl *cl, rb_timed *e, const rb_timing_options *opt,
                          const double *points, rb_cl_job *j)
{
    const rb_reconstruction *r = e->recon;
    int bits = jobs[e->job].stored;
    if (!jobs[e->job].gradient && !bits) return prepare_job(cl, e, r, opt, points, j);
    rb_volume stored = *r->volume;
    size_t bytes = rb_volume_count(&stored) * sizeof(float);
    double stored_bits;
    const rb_storage storage = {bits == 8 ? RB_STORE_U8 : RB_STORE_U16, 0};
    if (bits && !(stored.samples = malloc(bytes))) return rb_no_memory("the stored samples");
    if (bits) memcpy(stored.samples, r->volume->samples, bytes);
    rb_reconstruction mode;
    int st = bits ? rb_storage_apply(&storage, stored.samples, stored.n,
                                          rb_lattice_cosets(stored.lattice_kind), &stored_bits) : RB_OK;
    if (!st) st = rb_reconstruction_make(&mode, bits ? &stored : r->volume, &r->filter, r->edge);
    if (!st) st = rb_reconstruction_set_gradient(&mode, jobs[e->job].gradient);
    if (!st) st = rb_reconstruction_set_stored(&mode, bits);
    if (!st) st = prepare_job(cl, e, &mode, opt, points, j);
    rb_reconstruction_release(&mode);
    if (bits) free(stored.samples);
    return st;
}

static int prepare_job(rb_cl *cl, rb_timed *e, const rb_reconstruction *r,
                       const rb_timing_options *opt, const double *points, rb_cl_job *j)
{
    int kind = jobs[e->job].kind, m[3];
    if (kind == PEAK) {
        return rb_peak_prepare(cl, jobs[e->job].method, opt->volume_samples, j,
                               &e->t.evaluations);
    }
    if (kind == RENDER) {
        rb_render_job job = {r, r->volume->iso, opt->camera, 0, NULL};
        e->t.evaluations = (double)opt->camera.width * opt->camera.height;
        return rb_render_prepare(cl, &job, j);
    }
    if (kind == RESAMPLE) {
        rb_resample_job job = resample_job(r);
        rb_resample_size(&job, r->volume->n, m);
        e->t.evaluations = (double)m[0] * m[1] * m[2];
        return rb_resample_prepare(cl, &job, jobs[e->job].method, j);
    }
    rb_probe_job job = {r, jobs[e->job].value_only, jobs[e->job].bound, jobs[e->job].general};
    e->t.evaluations = (double)opt->points;
    return rb_probe_prepare(cl, &job, points, opt->points, j);
}

/* An entry set up: on the device (*id unused), or in its baseline (*id, -1 if declined). */
static int prepare(rb_cl *cl, rb_timed *e, const rb_timing_options *opt, const double *points,
                   rb_cl_job *j, int *id)
{
    char spec[256];
    if (!e->baseline) return prepare_device(cl, e, opt, points, j);
    rb_filter_format(&e->recon->filter, spec, sizeof spec);
    e->t.evaluations = (double)opt->points;
    int st = rb_baseline_prepare(e->baseline, e->implementation, jobs[e->job].name, spec,
                                 opt->points, id);
    e->declined = *id < 0;
    return st;
}

/* The rounds of `count` timed entries (those not declined): entry[i] is rb_timed index,
 * ms[i * max + round] its times, against[i][0] the reference's and [1] the kernel's timed
 * index (-1: none). */
typedef struct {
    rb_timed *entries;
    rb_cl_job *device; /* per rb_timed entry */
    int *ids;          /* per rb_timed entry: its baseline's job */
    int *entry, (*against)[2];
    int count, rounds, max;
    double *ms;
} rounds;

/* Whether every entry's median is known to the precision: its 95 % interval within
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

/* One run of timed entry i: on the device (kernel time) or in its baseline (wall time). */
static int run_entry(rb_cl *cl, const rounds *r, int i, double *ms)
{
    int at = r->entry[i];
    const rb_timed *e = &r->entries[at];
    if (e->baseline) return rb_baseline_run(e->baseline, r->ids[at], ms);
    return rb_cl_run_once(cl, r->device[at].launches, r->device[at].nlaunches, ms);
}

/* One round: every entry once, in an order shuffled by the generator (Fisher-Yates). */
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
        int st = run_entry(cl, r, order[i], &r->ms[(size_t)order[i] * r->max + r->rounds]);
        if (st) return st;
    }
    r->rounds++;
    return RB_OK;
}

/* The median of the per-round ratios of timed entry i's times to timed entry k's, with its
 * interval; NaN without k. */
static void ratio(const rounds *r, int i, int k, double *scratch, double *median, double *low,
                  double *high)
{
    *median = *low = *high = NAN;
    if (k < 0) return;
    const double *mine = r->ms + (size_t)i * r->max, *theirs = r->ms + (size_t)k * r->max;
    for (int n = 0; n < r->rounds; n++) scratch[n] = mine[n] / theirs[n];
    rb_interval v = rb_median_interval(scratch, (size_t)r->rounds, 0.95);
    *median = v.median, *low = v.low, *high = v.high;
}

/* Timed entry i's statistics from the rounds. */
static void summarise(const rounds *r, int i, double *scratch)
{
    rb_timing *t = &r->entries[r->entry[i]].t;
    memcpy(scratch, r->ms + (size_t)i * r->max, r->rounds * sizeof *scratch);
    rb_interval v = rb_median_interval(scratch, (size_t)r->rounds, 0.95);
    t->runs = r->rounds;
    t->median_ms = v.median, t->ci_low_ms = v.low, t->ci_high_ms = v.high, t->ci_level = v.level;
    t->min_ms = scratch[0], t->max_ms = scratch[r->rounds - 1];
    ratio(r, i, r->against[i][0], scratch, &t->relative, &t->relative_low, &t->relative_high);
    ratio(r, i, r->against[i][1], scratch, &t->versus_kernel, &t->versus_kernel_low,
          &t->versus_kernel_high);
}

/* Whether another round is due: fewer than min_runs, or (the budget not spent, counted from
 * `started`) a median not yet known to the precision; once the budget is spent, only while
 * fewer than min(min_runs, FEWEST_RUNS) have run. */
static int round_due(const rounds *r, const rb_timing_options *opt, double started,
                     double budget, double *scratch)
{
    int spent = rb_seconds() - started >= budget;
    int fewest = spent && opt->min_runs > FEWEST_RUNS ? FEWEST_RUNS : opt->min_runs;
    if (r->rounds >= r->max) return 0;
    if (r->rounds < fewest) return 1;
    return !spent && !precise_enough(r, opt->precision, scratch);
}

/* The warm-up and the rounds, until round_due says no more; progress on stderr unless quiet. */
static int measure_rounds(rb_cl *cl, rounds *r, const rb_timing_options *opt, double started,
                          int quiet)
{
    double *scratch = malloc(r->max * sizeof *scratch), warm_up;
    int *order = malloc(r->count * sizeof *order), st = RB_OK;
    rb_rng rng = {1};
    double budget = opt->budget_s > 0 ? opt->budget_s : r->count * opt->target_ms / 1000;
    if (!scratch || !order) st = rb_no_memory("the rounds");
    for (int i = 0; i < r->count && !st; i++) st = run_entry(cl, r, i, &warm_up);
    double t0 = rb_seconds(), shown = t0;
    while (!st && round_due(r, opt, started, budget, scratch)) {
        st = run_round(cl, r, &rng, order);
        if (!quiet && rb_seconds() - shown >= 10) { /* progress on a long job */
            shown = rb_seconds();
            fprintf(stderr, "time: %d rounds, %.0f s of a %.0f s budget (set-up included)\n",
                    r->rounds, shown - started, budget);
        }
    }
    if (!st && !quiet)
        fprintf(stderr, "time: %d rounds of %d entries in %.1f s, %.1f s with the set-up and "
                "warm-up (budget %.0f s)\n", r->rounds, r->count, rb_seconds() - t0,
                rb_seconds() - started, budget);
    if (!st && !quiet && r->rounds < opt->min_runs && r->rounds < r->max)
        fprintf(stderr, "time: the budget was spent after %d of the %d rounds of --runs: "
                "intervals from %d rounds\n", r->rounds, opt->min_runs, r->rounds);
    for (int i = 0; i < r->count && !st; i++) summarise(r, i, scratch);
    free(scratch);
    free(order);
    return st;
}

/* The timed index of the device entry of `job` and reconstruction `recon`, or -1. */
static int find_kernel(const rounds *r, int job, const rb_reconstruction *recon)
{
    for (int i = 0; recon && i < r->count; i++) {
        const rb_timed *e = &r->entries[r->entry[i]];
        if (e->job == job && e->recon == recon && !e->baseline) return i;
    }
    return -1;
}

/* Every entry set up in turn, with progress; the timed ones listed, each with what it is
 * compared to. */
static int prepare_all(rb_cl *cl, rounds *r, int count, const rb_reconstruction *reference,
                       const rb_timing_options *opt, const double *points)
{
    int st = RB_OK;
    for (int i = 0; i < count && !st; i++) {
        rb_timed *e = &r->entries[i];
        char name[256] = "the device";
        if (e->recon) rb_reconstruction_name(e->recon, name, sizeof name);
        fprintf(stderr, "time: setting up %s %d/%d: %s%s%s\n", jobs[e->job].name, i + 1, count,
                name, e->baseline ? " in " : "",
                e->baseline ? e->baseline->names[e->implementation] : "");
        if (!(st = prepare(cl, e, opt, points, &r->device[i], &r->ids[i])) && !e->declined)
            r->entry[r->count++] = i;
    }
    for (int i = 0; i < r->count && !st; i++) {
        const rb_timed *e = &r->entries[r->entry[i]];
        r->against[i][0] = find_kernel(r, e->job, reference);
        r->against[i][1] = e->baseline ? find_kernel(r, e->job, e->recon) : -1;
    }
    return st;
}

int rb_time_interleaved(rb_cl *cl, rb_timed *entries, int count,
                        const rb_reconstruction *reference, const rb_timing_options *opt)
{
    double started = rb_seconds();
    int max = opt->max_runs < MAX_RUNS ? opt->max_runs : MAX_RUNS, probes = 0;
    for (int i = 0; i < count; i++) probes |= jobs[entries[i].job].kind == PROBE;
    rounds r = {entries, calloc((size_t)count, sizeof(rb_cl_job)), calloc((size_t)count, sizeof(int)),
                calloc((size_t)count, sizeof(int)), calloc((size_t)count, sizeof *r.against), 0, 0,
                max, malloc((size_t)count * max * sizeof(double))};
    double *points = probes ? rb_probe_random_points(opt->points, 1) : NULL;
    int st = r.device && r.ids && r.entry && r.against && r.ms && (points || !probes)
                 ? RB_OK : rb_no_memory("the timed jobs");
    for (int i = 0; i < count; i++) {
        memset(&entries[i].t, 0, sizeof entries[i].t);
        entries[i].declined = 0;
    }
    if (!st) st = prepare_all(cl, &r, count, reference, opt, points);
    if (!st && r.count == 0) {
        rb_error("time: nothing to time (every entry was declined)");
        st = RB_ERR_INPUT;
    }
    if (!st) st = measure_rounds(cl, &r, opt, started, 0);
    for (int i = 0; r.device && i < count; i++) rb_cl_job_release(&r.device[i]);
    free(r.device);
    free(r.ids);
    free(r.entry);
    free(r.against);
    free(r.ms);
    free(points);
    return st;
}

int rb_time_repeat(rb_cl *cl, rb_cl_job *j, int runs, double evaluations, rb_timing *t)
{
    if (runs < 1 || runs > MAX_RUNS) {
        rb_error("time: %d runs (1 to %d)", runs, MAX_RUNS);
        return RB_ERR_INPUT;
    }
    rb_timed e = {.job = -1};
    int entry = 0, id = 0, against[1][2] = {{-1, -1}};
    rounds r = {&e, j, &id, &entry, against, 1, 0, runs, malloc((size_t)runs * sizeof(double))};
    rb_timing_options opt = rb_timing_defaults();
    opt.min_runs = opt.max_runs = runs;
    opt.budget_s = 1e9; /* exactly `runs` rounds, however long */
    int st = r.ms ? measure_rounds(cl, &r, &opt, rb_seconds(), 1) : rb_no_memory("the timed runs");
    free(r.ms);
    e.t.evaluations = evaluations;
    *t = e.t;
    return st;
}

void rb_timing_write_header(FILE *fp)
{
    rb_columns_write_header(fp, RB_TABLE_TIMINGS);
}

void rb_timing_write_row(FILE *fp, const rb_cl *cl, const rb_timed *e,
                         const rb_reconstruction *reference, const rb_timing_options *opt)
{
    const rb_timing *t = &e->t;
    char ref[256] = "", host[256] = "", volume[4200] = "";
    char device[sizeof cl->device_name + sizeof cl->platform_name + sizeof cl->driver + 8];
    if (!isnan(t->relative)) rb_filter_format(&reference->filter, ref, sizeof ref);
    if (e->baseline) snprintf(device, sizeof device, "host CPU");
    else snprintf(device, sizeof device, "%s (%s, %s)", cl->device_name, cl->platform_name, cl->driver);
    if (e->recon) rb_volume_format(e->recon->volume, volume, sizeof volume);
    gethostname(host, sizeof host - 1);
    if (e->recon) rb_filter_write_columns(fp, &e->recon->filter);
    else fputc(',', fp); /* a peak: no filter */
    fputc(',', fp);
    rb_csv_field(fp, opt->series);
    fprintf(fp, ",%s,", jobs[e->job].name);
    rb_csv_field(fp, volume);
    fputc(',', fp);
    rb_csv_field(fp, device);
    fputc(',', fp);
    rb_csv_field(fp, host);
    fputc(',', fp);
    rb_csv_field(fp, e->baseline ? e->baseline->names[e->implementation] : "opencl");
    int kind = jobs[e->job].kind;
    const double size[] = {kind == PROBE ? t->evaluations : NAN,
                           kind == RENDER ? opt->camera.width : NAN,
                           kind == RENDER ? opt->camera.height : NAN, t->evaluations, t->runs};
    rb_csv_numbers(fp, size, RB_COUNT(size));
    const double per_eval = 1e6 / t->evaluations;
    const double cost[] = {t->median_ms, t->min_ms, t->max_ms, t->ci_low_ms, t->ci_high_ms,
                           t->median_ms * per_eval, t->ci_low_ms * per_eval,
                           t->ci_high_ms * per_eval};
    rb_csv_numbers(fp, cost, RB_COUNT(cost));
    fputc(',', fp);
    rb_csv_field(fp, ref);
    const double relative[] = {t->relative, t->relative_low, t->relative_high};
    rb_csv_numbers(fp, relative, RB_COUNT(relative));
    rb_probe_counts c = {NAN, NAN, NAN, NAN};
    if (e->recon && kind == PROBE && !e->recon->exact)
        c = rb_probe_operations(&e->recon->kernel, jobs[e->job].value_only);
    const double counts[] = {c.loads, c.rows, c.bytes, c.operations};
    rb_csv_numbers(fp, counts, RB_COUNT(counts));
    const double versus[] = {t->versus_kernel, t->versus_kernel_low, t->versus_kernel_high};
    rb_csv_numbers(fp, versus, RB_COUNT(versus));
    fputc('\n', fp);
}
