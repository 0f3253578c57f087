/* reconbench probe (SPEC §9): value and exact gradient at given points. */
#include "cli.h"
#include "commands.h"
#include "common.h"
#include "config.h"
#include "csv.h"
#include "probe.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

static const char usage_probe[] =
    "usage: reconbench probe --filter SPEC [--volume SPEC] (--points FILE | --random N)\n"
    "                        [--seed S] [--edge zero|clamp] [-o FILE] [--repeat R]\n"
    "                        [--device N] [--kernels DIR]\n"
    "\n"
    "Evaluates the reconstruction of the volume's samples by the filter (or, with\n"
    "--filter exact, the volume's analytic signal) and its exact gradient at each point.\n"
    "\n"
    "  --filter SPEC    a filter of `reconbench list`, or exact\n"
    "  --volume SPEC    ml[:n=40,fm=6,alpha=0.25,layout=cell|endpoints] (default ml),\n"
    "                   cube[:n=40,side=1], raw:path=F,n=NX,NY,NZ,type=u8|u16|f32\n"
    "  --points FILE    CSV with header x,y,z (world coordinates, box [-1,1]^3)\n"
    "  --random N       N seeded uniform random points in [-1,1]^3 instead (--seed, default 1)\n"
    "  --edge MODE      samples outside the lattice: zero (default) or clamp\n"
    "  -o FILE          output CSV x,y,z,value,grad_x,grad_y,grad_z (default stdout)\n"
    "  --repeat R       time R kernel runs after a warm-up; report on stderr\n"
    "  --device N       device index from `reconbench devices` (or RECONBENCH_DEVICE)\n"
    "  --kernels DIR    kernel folder (or RECONBENCH_KERNELS; default " RB_KERNELS_DIR ")\n";

typedef struct {
    const char *filter, *volume, *points, *output, *device, *kernels;
    int edge;
    long random, repeat;
    unsigned long long seed;
} probe_args;

static int parse_probe_args(int argc, char **argv, probe_args *a)
{
    static const struct option opts[] = {
        {"filter", required_argument, 0, 'f'}, {"volume", required_argument, 0, 'v'},
        {"points", required_argument, 0, 'p'}, {"random", required_argument, 0, 'r'},
        {"seed", required_argument, 0, 's'},   {"edge", required_argument, 0, 'e'},
        {"repeat", required_argument, 0, 'n'}, {"device", required_argument, 0, 'd'},
        {"kernels", required_argument, 0, 'k'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    long seed = 1;
    int c;
    *a = (probe_args){.volume = "ml", .edge = RB_EDGE_ZERO, .seed = 1};
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'f':
            if (a->filter) return usage_error("probe", "second --filter", optarg);
            a->filter = optarg;
            break;
        case 'v': a->volume = optarg; break;
        case 'p': a->points = optarg; break;
        case 'o': a->output = optarg; break;
        case 'e':
            if (parse_edge(optarg, "probe", &a->edge)) return RB_ERR_INPUT;
            break;
        case 'd': a->device = optarg; break;
        case 'k': a->kernels = optarg; break;
        case 'r':
            if (parse_count(optarg, "--random", 1, 1L << 30, &a->random)) return RB_ERR_INPUT;
            break;
        case 'n':
            if (parse_count(optarg, "--repeat", 1, 1000, &a->repeat)) return RB_ERR_INPUT;
            break;
        case 's':
            if (parse_count(optarg, "--seed", 0, 1L << 62, &seed)) return RB_ERR_INPUT;
            a->seed = (unsigned long long)seed;
            break;
        case 'h': fputs(usage_probe, stdout); return RB_HELP_SHOWN;
        case ':': return usage_error("probe", "missing value after", argv[optind - 1]);
        default: return usage_error("probe", "unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc) return usage_error("probe", "unexpected argument", argv[optind]);
    if (!a->filter) return usage_error("probe", "missing option", "--filter");
    if (!a->points == !a->random)
        return usage_error("probe", "give exactly one of", "--points FILE, --random N");
    return RB_OK;
}

static void report_timing(const rb_cl *cl, const char *filter, size_t count, double *ms, int runs)
{
    rb_sort_doubles(ms, (size_t)runs);
    double median = rb_median_of_sorted(ms, (size_t)runs);
    fprintf(stderr,
            "probe: %s, %zu points, value+gradient: median %.3f ms (min %.3f, max %.3f) over %d "
            "runs = %.2f Mpts/s on %s\n",
            filter, count, median, ms[0], ms[runs - 1], runs, count / (median * 1e3),
            cl->device_name);
}

/* Loads what the probe needs: the filter (or exact), the volume, the points. */
static int prepare_probe(const probe_args *a, rb_filter *filter, int *exact, rb_volume *v,
                         double **xyz, size_t *count)
{
    *exact = strcmp(a->filter, "exact") == 0;
    if (!*exact && rb_filter_parse(a->filter, filter)) return RB_ERR_INPUT;
    if (rb_volume_parse(a->volume, v)) return RB_ERR_INPUT;
    if (*exact && !rb_volume_has_truth(v)) {
        rb_error("--filter exact needs a volume with an analytic signal (ml or cube), not '%s'",
                 a->volume);
        return RB_ERR_INPUT;
    }
    if (a->points) {
        int st = rb_csv_read_points(a->points, xyz, count);
        if (st) return st;
    } else {
        *count = (size_t)a->random;
        if (!(*xyz = rb_probe_random_points(*count, a->seed))) {
            rb_error("out of memory for %zu points", *count);
            return RB_ERR_RUNTIME;
        }
    }
    return rb_volume_load(v);
}

int cmd_probe(int argc, char **argv)
{
    probe_args a;
    int st = parse_probe_args(argc, argv, &a), index, exact = 0;
    if (st) return st;
    rb_filter filter;
    rb_volume v = {0};
    double *xyz = NULL, ms[1000];
    float *out = NULL;
    size_t count = 0;
    rb_cl cl = {0};
    rb_output o = {0};
    if ((st = rb_cl_device_index(a.device, &index)) ||
        (st = prepare_probe(&a, &filter, &exact, &v, &xyz, &count)))
        goto done;
    if (!(out = malloc((count ? count : 1) * 4 * sizeof(float)))) {
        rb_error("out of memory for %zu results", count);
        st = RB_ERR_RUNTIME;
        goto done;
    }
    rb_probe_job job = {&v, exact ? NULL : &filter, a.edge, 0, RB_BOUND_NONE};
    rb_runs runs = {(int)a.repeat, (int)a.repeat, 0, 0};
    if ((st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_probe_device(&cl, &job, xyz, count, out, a.repeat ? &runs : NULL, ms)) ||
        (st = rb_output_open(&o, a.output)))
        goto done;
    rb_probe_write(o.fp, xyz, count, out);
    st = rb_output_commit(&o);
    if (st == RB_OK && a.repeat) report_timing(&cl, a.filter, count, ms, (int)a.repeat);
done:
    if (o.fp) rb_output_abort(&o);
    rb_cl_close(&cl);
    rb_volume_free(&v);
    free(xyz);
    free(out);
    return st;
}
