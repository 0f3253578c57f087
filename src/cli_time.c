/* reconbench time (SPEC §7, §9): kernel timings per filter, timings.csv. */
#include "cli.h"
#include "commands.h"
#include "common.h"
#include "csv.h"
#include "timing.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_time[] =
    "usage: reconbench time [--filter SPEC]... [--sweep NAME]... --job JOB\n"
    "                       [--points N] [--size WxH] [--volume SPEC] [--runs N]\n"
    "                       [--target-ms T] [-o FILE] [--device N] [--kernels DIR]\n"
    "\n"
    "Kernel time from OpenCL profiling events: a warm-up, then at least\n"
    "--runs N runs (default 5), more until their total reaches --target-ms (default 2000).\n"
    "As timings.csv:\n"
    "filter,job,device,width,height,evaluations,runs,median_ms,min_ms,max_ms,ns_per_eval\n"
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
    const char *output, *device, *kernels, *volume;
    rb_timing_options opt;
    int have_job;
} time_args;

static int parse_time_args(int argc, char **argv, time_args *a)
{
    static const struct option opts[] = {
        {"filter", required_argument, 0, 'f'},    {"sweep", required_argument, 0, 's'},
        {"job", required_argument, 0, 'j'},       {"points", required_argument, 0, 'p'},
        {"size", required_argument, 0, 'z'},      {"volume", required_argument, 0, 'v'},
        {"runs", required_argument, 0, 'r'},      {"target-ms", required_argument, 0, 't'},
        {"device", required_argument, 0, 'd'},    {"kernels", required_argument, 0, 'k'},
        {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
    int c;
    long n;
    memset(a, 0, sizeof *a);
    a->volume = "ml";
    a->opt = rb_timing_defaults();
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        int st = RB_OK;
        switch (c) {
        case 'f': st = cli_add_filter(&a->set, "time", optarg); break;
        case 's': st = cli_add_sweep(&a->set, "time", optarg); break;
        case 'j':
            st = rb_timing_job(optarg, &a->opt.job);
            a->have_job = 1;
            break;
        case 'p':
            st = parse_count(optarg, "--points", 1, 1L << 26, &n);
            a->opt.points = (size_t)n;
            break;
        case 'z': st = parse_size(optarg, &a->opt.camera.width, &a->opt.camera.height); break;
        case 'r':
            st = parse_count(optarg, "--runs", 1, 1000, &n);
            a->opt.min_runs = (int)n;
            break;
        case 't': st = parse_real(optarg, "--target-ms", 0, 1e7, &a->opt.target_ms); break;
        case 'v': a->volume = optarg; break;
        case 'o': a->output = optarg; break;
        case 'd': a->device = optarg; break;
        case 'k': a->kernels = optarg; break;
        case 'h': fputs(usage_time, stdout); return RB_HELP_SHOWN;
        case ':': return usage_error("time", "missing value after", argv[optind - 1]);
        default: return usage_error("time", "unknown option", argv[optind - 1]);
        }
        if (st) return st;
    }
    if (optind < argc) return usage_error("time", "unexpected argument", argv[optind]);
    if (a->set.nfilters + a->set.nsweeps == 0) return usage_error("time", "missing option", "--filter");
    if (!a->have_job) return usage_error("time", "missing option", "--job");
    return RB_OK;
}

int cmd_time(int argc, char **argv)
{
    time_args a;
    int st = parse_time_args(argc, argv, &a), index, count = 0;
    if (st) return st;
    rb_filter *list = NULL;
    rb_volume v = {0};
    rb_cl cl = {0};
    rb_output o = {0};
    if ((st = rb_cl_device_index(a.device, &index)) ||
        (st = collect_filters(&a.set, &list, &count)) || (st = rb_volume_parse(a.volume, &v)))
        goto done;
    for (int i = 0; i < count; i++)
        if ((st = rb_timing_check(&a.opt, &list[i]))) goto done;
    if (a.opt.job == RB_JOB_RENDER && isnan(v.iso)) {
        rb_error("a raw volume has no isovalue to render: time it with --job probe");
        st = RB_ERR_INPUT;
        goto done;
    }
    double t0 = rb_seconds();
    if ((st = rb_volume_load(&v)) || (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_output_open(&o, a.output)))
        goto done;
    rb_timing_write_header(o.fp);
    for (int i = 0; i < count; i++) {
        char name[256];
        rb_timing t;
        rb_filter_format(&list[i], name, sizeof name);
        fprintf(stderr, "time %d/%d: %s %s, %.1f s elapsed\n", i + 1, count,
                rb_timing_job_name(a.opt.job), name, rb_seconds() - t0);
        if ((st = rb_time_filter(&cl, &v, &list[i], &a.opt, &t))) goto done;
        rb_timing_write_row(o.fp, &cl, &list[i], &a.opt, &t);
    }
    st = rb_output_commit(&o);
done:
    if (o.fp) rb_output_abort(&o);
    rb_cl_close(&cl);
    rb_volume_free(&v);
    free(list);
    return st;
}
