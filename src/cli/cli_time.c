/* reconbench time (SPEC §7, §9): kernel timings per filter, timings.csv. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "io/csv.h"
#include "study/timing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_time[] =
    "usage: reconbench time [--filter SPEC]... [--sweep NAME]... --job JOB\n"
    "                       [--points N] [--size WxH] [--volume SPEC] [--runs N]\n"
    "                       [--target-ms T] [--budget-s S] [--reference SPEC]\n"
    "                       [-o FILE] [--device N] [--kernels DIR]\n"
    "\n"
    "Kernel time from OpenCL profiling events, every filter of the job in the same rounds: all\n"
    "set up first, a warm-up run each, then rounds that run every filter once in an order\n"
    "shuffled per round (seeded), at least --runs N rounds (default 5), then more until every\n"
    "median is known to +-2 % (95 % interval, from 6 rounds) or --budget-s is spent (default:\n"
    "--target-ms T per filter, default 2000). The reference filter (--reference, default tent;\n"
    "timed too, written only if asked for) gives each filter's relative cost: the median of\n"
    "its per-round ratios. As timings.csv:\n"
    "filter,job,device,width,height,evaluations,runs,median_ms,min_ms,max_ms,ns_per_eval,\n"
    "ci_low_ms,ci_high_ms,rounds,reference,relative_cost,relative_ci_low,relative_ci_high\n"
    "\n"
    "  --job probe         value and gradient at --points N seeded random points (default\n"
    "                      1048576); probe-value: value only; evaluations = points\n"
    "  --job render        a --size WxH render (default 512x512) of the volume's isosurface;\n"
    "                      evaluations = rays (pixels)\n"
    "  --job resample      the volume resampled at scale 2 on every axis by the separable\n"
    "                      method (three passes, O(r)); resample-brute: by the 3D filter at\n"
    "                      every output point (O(r^3)); evaluations = output samples\n"
    "  --job probe-loads   the machine's bounds for the probe: only its loads (same\n"
    "                      addresses, summed); probe-arith, probe-value-arith: only the\n"
    "                      arithmetic of probe or probe-value (no loads)\n"
    "  --volume SPEC       default ml\n"
    "  -o FILE             output CSV (default stdout)\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels, *volume, *reference;
    rb_timing_options opt;
    int have_job;
} time_args;

/* time's own options: the job and how it is timed. */
static int take_time_option(int c, const char *arg, void *args)
{
    time_args *a = args;
    long n;
    switch (c) {
    case 'j':
        a->have_job = 1;
        return rb_timing_job(arg, &a->opt.job);
    case 'p': return parse_amount(arg, "--points", 1, 1L << 26, &a->opt.points);
    case 'r':
        if (parse_count(arg, "--runs", 1, 1000, &n)) return RB_ERR_INPUT;
        a->opt.min_runs = (int)n;
        return RB_OK;
    case 't': return parse_real(arg, "--target-ms", 0, 1e7, &a->opt.target_ms);
    case 'b': return parse_real(arg, "--budget-s", 0, 1e6, &a->opt.budget_s);
    case 'f': a->reference = arg; return RB_OK;
    }
    return RB_OK;
}

static int parse_time_args(int argc, char **argv, time_args *a)
{
    static const struct option own[] = {
        {"job", required_argument, 0, 'j'},  {"points", required_argument, 0, 'p'},
        {"runs", required_argument, 0, 'r'}, {"target-ms", required_argument, 0, 't'},
        {"budget-s", required_argument, 0, 'b'}, {"reference", required_argument, 0, 'f'},
        {0, 0, 0, 0}};
    static const cli_command command = {"time", usage_time, own, take_time_option};
    memset(a, 0, sizeof *a);
    a->volume = "ml";
    a->reference = "tent";
    a->opt = rb_timing_defaults();
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filters = &a->set, .volume = &a->volume, .image = &a->opt.camera};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (a->set.nfilters + a->set.nsweeps == 0) return usage_error("time", "missing option", "--filter");
    if (!a->have_job) return usage_error("time", "missing option", "--job");
    return RB_OK;
}

/* The reconstructions the rounds time: the filters, then the reference unless it is one of
 * them; *reference: its index. */
static int make_reconstructions(const cli_session *s, const rb_filter *reference,
                                const rb_volume *v, rb_reconstruction *recons, int *at)
{
    char name[256], ref[256];
    int st = RB_OK;
    rb_filter_format(reference, ref, sizeof ref);
    *at = s->count;
    for (int i = 0; i < s->count && !st; i++) {
        rb_filter_format(&s->filters[i], name, sizeof name);
        if (strcmp(name, ref) == 0) *at = i;
        st = rb_reconstruction_make(&recons[i], v, &s->filters[i], RB_EDGE_ZERO);
    }
    if (!st && *at == s->count) st = rb_reconstruction_make(&recons[s->count], v, reference, RB_EDGE_ZERO);
    return st;
}

int cmd_time(int argc, char **argv)
{
    time_args a;
    int st = parse_time_args(argc, argv, &a), reference = 0;
    if (st) return st;
    cli_session s;
    rb_volume v = {0};
    rb_filter ref;
    rb_reconstruction *recons = NULL;
    rb_timing *t = NULL;
    if ((st = cli_session_begin(&s, &a.set, a.device)) || (st = rb_filter_parse(a.reference, &ref)) ||
        (st = rb_volume_parse(a.volume, &v)))
        goto done;
    for (int i = 0; i < s.count; i++)
        if ((st = rb_timing_check(&a.opt, &s.filters[i]))) goto done;
    if ((st = rb_timing_check(&a.opt, &ref))) goto done;
    if (a.opt.job == RB_JOB_RENDER && isnan(v.iso)) {
        rb_error("a raw volume has no isovalue to render: time it with --job probe");
        st = RB_ERR_INPUT;
        goto done;
    }
    recons = calloc((size_t)s.count + 1, sizeof *recons);
    t = calloc((size_t)s.count + 1, sizeof *t);
    if (!recons || !t) {
        st = rb_no_memory("the timed filters");
        goto done;
    }
    if ((st = rb_volume_load(&v)) || (st = cli_session_open(&s, a.kernels, a.output)) ||
        (st = make_reconstructions(&s, &ref, &v, recons, &reference)))
        goto done;
    int timed = s.count + (reference == s.count);
    if ((st = rb_time_interleaved(&s.cl, recons, timed, reference, &a.opt, t))) goto done;
    rb_timing_write_header(s.out.fp);
    for (int i = 0; i < s.count; i++)
        rb_timing_write_row(s.out.fp, &s.cl, &s.filters[i], &ref, &a.opt, &t[i]);
    st = rb_output_commit(&s.out);
done:
    for (int i = 0; recons && i <= s.count; i++) rb_reconstruction_release(&recons[i]);
    free(recons);
    free(t);
    cli_session_end(&s);
    rb_volume_free(&v);
    return st;
}
