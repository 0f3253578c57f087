/* reconbench time (SPEC §7, §9, issue 15): timings per filter, job and implementation,
 * timings.csv. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "catalogue/lattice.h"
#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "study/timing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_JOBS 16
#define MAX_BASELINES 4

static const char usage_time[] =
    "usage: reconbench time [--filter SPEC]... [--sweep NAME]... --job JOB [--job JOB]...\n"
    "                       [--baseline COMMAND]... [--points N] [--size WxH] [--volume SPEC]\n"
    "                       [--runs N] [--target-ms T] [--budget-s S] [--reference SPEC]\n"
    "                       [--series NAME] [-o FILE] [--device N] [--kernels DIR]\n"
    "\n"
    "Every job of every filter (and every baseline's, below) timed in the same rounds: all set\n"
    "up first, a warm-up run each, then rounds that run each entry once in an order shuffled\n"
    "per round (seeded), at least --runs N rounds (default 5), then more until every median is\n"
    "known to +-2 % (95 % interval, from 6 rounds) or --budget-s S is spent, counted from the\n"
    "set-up's start (default: --target-ms T per entry, default 2000); a budget spent before N\n"
    "rounds ends them after min(N, 3). Kernel time from OpenCL profiling events. The reference\n"
    "filter (--reference, default tent; timed too, written only if asked for) gives each entry's\n"
    "relative cost: the median of its per-round ratios to the reference's kernel of the same\n"
    "job. As timings.csv (its columns: reconbench columns, results/COLUMNS.md).\n"
    "\n"
    "  --job probe         value and gradient at --points N seeded random points (default\n"
    "                      1048576); probe-value: value only; evaluations = points\n"
    "  --job render        a --size WxH render (default 512x512) of the volume's isosurface;\n"
    "                      evaluations = rays (pixels)\n"
    "  --job resample      the volume resampled at scale 2 on every axis by the separable\n"
    "                      method (three passes, O(r)); resample-brute: by the 3D filter at\n"
    "                      every output point (O(r^3)); evaluations = output samples\n"
    "  --job probe-loads   the machine's bounds for the probe: only its loads (same\n"
    "                      addresses, summed; probe-value-loads: those of probe-value, a\n"
    "                      vector a row of taps); probe-arith, probe-value-arith: only the\n"
    "                      arithmetic of probe or probe-value (no loads)\n"
    "  --job probe-central probe and render with the gradient by central differences of the\n"
    "                      reconstruction (probe-central, render-central) or reconstructed\n"
    "                      lattice gradients (probe-lattice, render-lattice): --gradient's\n"
    "                      modes, as quality measures them\n"
    "  --job probe-u16     probe and render with the samples stored u16 or u8 and read so by\n"
    "                      the device (probe-u16, probe-u8, render-u16, render-u8): what the\n"
    "                      narrower loads cost, beside the float jobs (not for prefiltered or\n"
    "                      texture filters)\n"
    "  --job probe-general probe and probe-value with every tap weighed by the family's\n"
    "                      general profile (probe-general, probe-value-general), not by the\n"
    "                      tap polynomials that are the piecewise polynomials' best-known\n"
    "                      form (or the pass-band's rows a position): what that form saves\n"
    "                      (for other families: as probe)\n"
    "  --job peak-flops    the device's limits, no filter needed: float FMAs (peak-flops),\n"
    "                      random 4-byte loads from an array the size of the volume\n"
    "                      (peak-gather), floats in vectors of 16 from 16 KiB, inside the\n"
    "                      L1 cache (peak-load-cached), bytes streamed (peak-bandwidth);\n"
    "                      evaluations = those operations a run\n"
    "  --baseline COMMAND  a program that runs the probe jobs its own way (bench/baseline_omp.c,\n"
    "                      bench/baseline_scipy.py: protocol in src/study/baseline.h), in the\n"
    "                      same rounds; its rows' kernel_speedup: its time over the kernel's\n"
    "  --volume SPEC       default ml; a filter of another lattice (bcc-..., fcc-...) is timed\n"
    "                      on the same ml signal sampled on its own lattice at about as many\n"
    "                      samples (the volume column says which)\n"
    "  --series NAME       the rows' series column (default 1; a study: the line number):\n"
    "                      rows of one series share their rounds, so only they compare\n"
    "  -o FILE             output CSV (default stdout)\n"
    "loads_per_eval, rows_per_eval, bytes_per_eval, operations_per_eval: what a probe point must\n"
    "do at the least, counted from the filter's formulas (src/jobs/probe.h), for its physical\n"
    "bound.\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels, *volume, *reference;
    const char *baselines[MAX_BASELINES];
    int jobs[MAX_JOBS], njobs, nbaselines;
    rb_timing_options opt;
} time_args;

/* time's own options: the jobs, the baselines and how they are timed. */
static int take_time_option(int c, const char *arg, void *args)
{
    time_args *a = args;
    long n;
    switch (c) {
    case 'j':
        if (a->njobs == MAX_JOBS) return usage_error("time", "too many --job (at most 16)", arg);
        return rb_timing_job(arg, &a->jobs[a->njobs++]);
    case 'B':
        if (a->nbaselines == MAX_BASELINES)
            return usage_error("time", "too many --baseline (at most 4)", arg);
        a->baselines[a->nbaselines++] = arg;
        return RB_OK;
    case 'p': return parse_amount(arg, "--points", 1, 1L << 26, &a->opt.points);
    case 'r':
        if (parse_count(arg, "--runs", 1, 1000, &n)) return RB_ERR_INPUT;
        a->opt.min_runs = (int)n;
        return RB_OK;
    case 't': return parse_real(arg, "--target-ms", 0, 1e7, &a->opt.target_ms);
    case 'b': return parse_real(arg, "--budget-s", 0, 1e6, &a->opt.budget_s);
    case 'f': a->reference = arg; return RB_OK;
    case 's': a->opt.series = arg; return RB_OK;
    }
    return RB_OK;
}

static int only_peaks(const time_args *a)
{
    for (int i = 0; i < a->njobs; i++)
        if (!rb_timing_job_is_peak(a->jobs[i])) return 0;
    return 1;
}

static int parse_time_args(int argc, char **argv, time_args *a)
{
    static const struct option own[] = {
        {"job", required_argument, 0, 'j'},  {"points", required_argument, 0, 'p'},
        {"runs", required_argument, 0, 'r'}, {"target-ms", required_argument, 0, 't'},
        {"budget-s", required_argument, 0, 'b'}, {"reference", required_argument, 0, 'f'},
        {"baseline", required_argument, 0, 'B'}, {"series", required_argument, 0, 's'},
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
    if (!a->njobs) return usage_error("time", "missing option", "--job");
    if (a->set.nfilters + a->set.nsweeps == 0 && !only_peaks(a))
        return usage_error("time", "missing option", "--filter");
    return RB_OK;
}

/* Whether every job can time every filter and the reference, and render the volume; the
 * baselines sample the default ml volume themselves, so they time that one only. */
static int check_jobs(const time_args *a, const cli_session *s, const rb_filter *ref,
                      const rb_volume *v)
{
    if (a->nbaselines) {
        rb_volume ml;
        char mine[256], theirs[256];
        rb_volume_format(v, mine, sizeof mine);
        if (rb_volume_parse("ml", &ml)) return RB_ERR_RUNTIME;
        rb_volume_format(&ml, theirs, sizeof theirs);
        if (strcmp(mine, theirs) != 0) {
            rb_error("--baseline times the default ml volume only (the baselines sample it "
                     "themselves), not --volume %s", a->volume);
            return RB_ERR_INPUT;
        }
    }
    for (int j = 0; j < a->njobs; j++) {
        if (rb_timing_job_is_peak(a->jobs[j])) continue;
        for (int i = 0; i <= s->count; i++)
            if (rb_timing_check(a->jobs[j], i < s->count ? &s->filters[i] : ref)) return RB_ERR_INPUT;
        if (rb_timing_job_is_render(a->jobs[j]) && isnan(v->iso)) {
            rb_error("a raw volume has no isovalue to render: time it with --job probe");
            return RB_ERR_INPUT;
        }
    }
    return RB_OK;
}

/* The volume each filter is timed on, by its lattice: the given volume on its own lattice and,
 * for a filter of another (the BCC and FCC families, or the reference beside them), the same
 * ml signal sampled on that lattice at about as many samples (rb_volume_on_lattice), loaded
 * once. */
static int volume_for(const rb_filter *f, const rb_volume *given, rb_volume *volumes,
                      const rb_volume **out)
{
    int kind = rb_family_lattice(f->family);
    rb_volume *v = &volumes[kind];
    if (!v->samples) {
        int st = rb_volume_on_lattice(given, kind, v);
        if (!st && (st = rb_volume_load(v))) rb_volume_free(v);
        if (st) return st;
        char spec[256];
        rb_volume_format(v, spec, sizeof spec);
        fprintf(stderr, "time: the %s filters on %s (%zu samples)\n", rb_lattice(kind)->name, spec,
                rb_volume_count(v));
    }
    *out = v;
    return RB_OK;
}

/* The reconstructions the rounds time: the filters, then the reference unless it is one of
 * them; *reference: its index. */
static int make_reconstructions(const cli_session *s, const rb_filter *reference,
                                const rb_volume *given, rb_volume *volumes,
                                rb_reconstruction *recons, int *at)
{
    char name[256], ref[256];
    int st = RB_OK;
    const rb_volume *v;
    rb_filter_format(reference, ref, sizeof ref);
    *at = s->count;
    for (int i = 0; i < s->count && !st; i++) {
        rb_filter_format(&s->filters[i], name, sizeof name);
        if (strcmp(name, ref) == 0) *at = i;
        if (!(st = volume_for(&s->filters[i], given, volumes, &v)))
            st = rb_reconstruction_make(&recons[i], v, &s->filters[i], RB_EDGE_ZERO);
    }
    if (!st && *at == s->count && !(st = volume_for(reference, given, volumes, &v)))
        st = rb_reconstruction_make(&recons[s->count], v, reference, RB_EDGE_ZERO);
    return st;
}

/* The entries: each job of each reconstruction (a peak once), then each baseline's
 * implementations of each probe job of each filter. Returns how many. */
static int plan_entries(const time_args *a, int filters, int timed, rb_reconstruction *recons,
                        rb_baseline *baselines, rb_timed *e)
{
    int n = 0;
    for (int j = 0; j < a->njobs; j++)
        for (int i = 0; i < (rb_timing_job_is_peak(a->jobs[j]) ? 1 : timed); i++)
            e[n++] = (rb_timed){.job = a->jobs[j],
                                .recon = rb_timing_job_is_peak(a->jobs[j]) ? NULL : &recons[i]};
    for (int b = 0; b < a->nbaselines; b++)
        for (int m = 0; m < baselines[b].count; m++)
            for (int j = 0; j < a->njobs; j++)
                for (int i = 0; i < filters && rb_timing_job_is_probe(a->jobs[j]); i++)
                    e[n++] = (rb_timed){.job = a->jobs[j], .recon = &recons[i],
                                        .baseline = &baselines[b], .implementation = m};
    return n;
}

static int start_baselines(const time_args *a, rb_baseline *baselines)
{
    for (int b = 0; b < a->nbaselines; b++)
        if (rb_baseline_start(&baselines[b], a->baselines[b])) return RB_ERR_RUNTIME;
    return RB_OK;
}

int cmd_time(int argc, char **argv)
{
    time_args a;
    int st = parse_time_args(argc, argv, &a), reference = 0;
    if (st) return st;
    cli_session s;
    rb_volume volumes[RB_LATTICE_KINDS] = {{0}}, v = {0};
    rb_filter ref;
    rb_reconstruction *recons = NULL;
    rb_timed *entries = NULL;
    rb_baseline baselines[MAX_BASELINES] = {{0}};
    if ((st = cli_session_begin(&s, &a.set, a.device)) || (st = rb_filter_parse(a.reference, &ref)) ||
        (st = rb_volume_parse(a.volume, &v)) || (st = check_jobs(&a, &s, &ref, &v)))
        goto done;
    size_t most = (size_t)a.njobs * (s.count + 1) * (1 + MAX_BASELINES * RB_BASELINE_MAX_IMPLEMENTATIONS);
    recons = calloc((size_t)s.count + 1, sizeof *recons);
    entries = calloc(most, sizeof *entries);
    if (!recons || !entries) {
        st = rb_no_memory("the timed filters");
        goto done;
    }
    if ((st = rb_volume_load(&v))) goto done;
    volumes[v.lattice_kind] = v, v.samples = NULL; /* freed as volumes[] */
    if ((st = cli_session_open(&s, a.kernels, a.output)) ||
        (st = make_reconstructions(&s, &ref, &volumes[v.lattice_kind], volumes, recons, &reference)) ||
        (st = start_baselines(&a, baselines)))
        goto done;
    a.opt.volume_samples = (size_t)v.n[0] * v.n[1] * v.n[2]; /* of the given volume */
    int count = plan_entries(&a, s.count, s.count + (reference == s.count), recons, baselines, entries);
    if ((st = rb_time_interleaved(&s.cl, entries, count, &recons[reference], &a.opt))) goto done;
    rb_timing_write_header(s.out.fp);
    for (int i = 0; i < count; i++)
        if (!entries[i].declined && entries[i].recon != &recons[s.count])
            rb_timing_write_row(s.out.fp, &s.cl, &entries[i], &recons[reference], &a.opt);
    st = rb_output_commit(&s.out);
done:
    for (int b = 0; b < MAX_BASELINES; b++) rb_baseline_stop(&baselines[b]);
    for (int i = 0; recons && i <= s.count; i++) rb_reconstruction_release(&recons[i]);
    free(recons);
    free(entries);
    cli_session_end(&s);
    rb_volume_free(&v);
    for (int k = 0; k < RB_LATTICE_KINDS; k++) rb_volume_free(&volumes[k]);
    return st;
}
