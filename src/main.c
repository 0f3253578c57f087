/* reconbench command line (SPEC §9): parses arguments, runs one subcommand, decides the exit
 * code (0 ok, 1 runtime failure, 2 usage or input error). */
#include "cl.h"
#include "common.h"
#include "config.h"
#include "csv.h"
#include "filters.h"
#include "metrics.h"
#include "probe.h"
#include "render.h"
#include "volume.h"

#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <sys/stat.h>
#include <time.h>

static const char usage_main[] =
    "usage: reconbench COMMAND [options]\n"
    "\n"
    "Benchmark of reconstruction filters for volume rendering (Marschner & Lobb 1994).\n"
    "\n"
    "commands:\n"
    "  list      the filter catalogue: families, parameters, defaults, domains, radius\n"
    "  devices   the OpenCL devices, numbered for --device\n"
    "  metrics   smoothing, postaliasing, overshoot and ripple of filters (metrics.csv)\n"
    "  probe     value and exact gradient of a reconstruction at given points\n"
    "  render    isosurface image (PNG) of a reconstruction, or the paper's figures\n"
    "\n"
    "reconbench COMMAND --help shows a command's options; reconbench --version the version.\n";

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
    const char *edge;
    long random, repeat;
    unsigned long long seed;
} probe_args;

static int usage_error(const char *command, const char *what, const char *text)
{
    rb_error("%s '%s' for %s (see reconbench %s --help)", what, text, command, command);
    return RB_ERR_INPUT;
}

static int parse_count(const char *text, const char *flag, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end || errno || v < lo || v > hi) {
        rb_error("bad value '%s' for %s (expected an integer from %ld to %ld)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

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
    *a = (probe_args){.volume = "ml", .edge = "zero", .seed = 1};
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
        case 'e': a->edge = optarg; break;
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
        case 'h': fputs(usage_probe, stdout); return -1;
        case ':': return usage_error("probe", "missing value after", argv[optind - 1]);
        default: return usage_error("probe", "unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc) return usage_error("probe", "unexpected argument", argv[optind]);
    if (!a->filter) return usage_error("probe", "missing option", "--filter");
    if (!a->points == !a->random)
        return usage_error("probe", "give exactly one of", "--points FILE, --random N");
    if (strcmp(a->edge, "zero") && strcmp(a->edge, "clamp"))
        return usage_error("probe", "bad --edge (allowed: zero, clamp)", a->edge);
    return RB_OK;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report_timing(const rb_cl *cl, const char *filter, size_t count, double *ms, int runs)
{
    qsort(ms, (size_t)runs, sizeof *ms, compare_double);
    double median = runs % 2 ? ms[runs / 2] : (ms[runs / 2 - 1] + ms[runs / 2]) / 2;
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

static int cmd_probe(int argc, char **argv)
{
    probe_args a;
    int st = parse_probe_args(argc, argv, &a), index, exact = 0;
    if (st) return st < 0 ? RB_OK : st;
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
    rb_probe_job job = {&v, exact ? NULL : &filter,
                        strcmp(a.edge, "clamp") ? RB_EDGE_ZERO : RB_EDGE_CLAMP};
    if ((st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_probe_device(&cl, &job, xyz, count, out, (int)a.repeat, ms)) ||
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

static int cmd_list(int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench list\n\nPrints the filter catalogue.\n", stdout);
            return RB_OK;
        }
        return usage_error("list", "unexpected argument", argv[1]);
    }
    rb_filter_list(stdout);
    return RB_OK;
}

static int cmd_devices(int argc, char **argv)
{
    if (argc > 1) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench devices\n\nLists OpenCL devices with the index that "
                  "--device N and RECONBENCH_DEVICE take.\n",
                  stdout);
            return RB_OK;
        }
        return usage_error("devices", "unexpected argument", argv[1]);
    }
    return rb_cl_list_devices(stdout);
}

static const char usage_metrics[] =
    "usage: reconbench metrics [--filter SPEC]... [--sweep NAME]... [-o FILE]\n"
    "       reconbench metrics --table1 [-o FILE]\n"
    "       reconbench metrics --match-trilinear [-o FILE]\n"
    "       common: [--grid N] [--fp32] [--device N] [--kernels DIR]\n"
    "\n"
    "Smoothing S, postaliasing P and overshoot O (paper section 5) and the sample-frequency\n"
    "ripple |h^| at (1,0,0), (1,1,0), (1,1,1), as metrics.csv:\n"
    "filter,family,radius,taps,smoothing,postaliasing,overshoot,ripple_100,ripple_110,ripple_111\n"
    "\n"
    "  --filter SPEC      a filter of `reconbench list` (repeatable)\n"
    "  --sweep NAME       cubic-mesh (B, C = 0, 1/9, ..., 1), wsinc (x_m = 2..6 by 0.02 and\n"
    "                     the radii where h^(1,0,0) = 0), table1, named (repeatable)\n"
    "  --table1           Table 1 of the paper: printed values beside ours, the difference,\n"
    "                     and whether ours rounds to the printed digits\n"
    "  --match-trilinear  the cubic (B, C) whose (S, P) equal trilinear's (paper: ~(0.26, 0.1))\n"
    "  --grid N           frequency nodes per half axis (multiple of 16; default by radius)\n"
    "  --fp32             single-precision kernels even where the device has fp64 (they\n"
    "                     are used anyway on devices without cl_khr_fp64)\n"
    "  -o FILE            output CSV (default stdout)\n";

typedef struct {
    const char *filters[256], *sweeps[16], *output, *device, *kernels;
    int nfilters, nsweeps, table1, match, fp32;
    long grid;
} metrics_args;

static int parse_metrics_args(int argc, char **argv, metrics_args *a)
{
    static const struct option opts[] = {
        {"filter", required_argument, 0, 'f'}, {"sweep", required_argument, 0, 's'},
        {"table1", no_argument, 0, 't'},       {"match-trilinear", no_argument, 0, 'm'},
        {"grid", required_argument, 0, 'g'},   {"fp32", no_argument, 0, '3'},
        {"device", required_argument, 0, 'd'},
        {"kernels", required_argument, 0, 'k'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    int c;
    memset(a, 0, sizeof *a);
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'f':
            if (a->nfilters == (int)RB_COUNT(a->filters))
                return usage_error("metrics", "too many filters at", optarg);
            a->filters[a->nfilters++] = optarg;
            break;
        case 's':
            if (a->nsweeps == (int)RB_COUNT(a->sweeps))
                return usage_error("metrics", "too many sweeps at", optarg);
            a->sweeps[a->nsweeps++] = optarg;
            break;
        case 't': a->table1 = 1; break;
        case '3': a->fp32 = 1; break;
        case 'm': a->match = 1; break;
        case 'o': a->output = optarg; break;
        case 'd': a->device = optarg; break;
        case 'k': a->kernels = optarg; break;
        case 'g':
            if (parse_count(optarg, "--grid", 16, 1024, &a->grid)) return RB_ERR_INPUT;
            if (a->grid % 16) return usage_error("metrics", "--grid must be a multiple of 16, not", optarg);
            break;
        case 'h': fputs(usage_metrics, stdout); return -1;
        case ':': return usage_error("metrics", "missing value after", argv[optind - 1]);
        default: return usage_error("metrics", "unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc) return usage_error("metrics", "unexpected argument", argv[optind]);
    int modes = (a->nfilters + a->nsweeps > 0) + a->table1 + a->match;
    if (modes == 0) return usage_error("metrics", "nothing to do: give", "--filter, --sweep, --table1 or --match-trilinear");
    if (modes > 1)
        return usage_error("metrics", "combine --filter/--sweep, --table1 and --match-trilinear?",
                           "use one at a time");
    return RB_OK;
}

/* The filters of --filter and --sweep, in the order given (all parsed before any work). */
static int collect_filters(const metrics_args *a, rb_filter **list, int *count)
{
    *list = malloc((a->nfilters ? a->nfilters : 1) * sizeof **list);
    *count = 0;
    if (!*list) return RB_ERR_RUNTIME;
    for (int i = 0; i < a->nfilters; i++)
        if (rb_filter_parse(a->filters[i], &(*list)[(*count)++])) return RB_ERR_INPUT;
    for (int i = 0; i < a->nsweeps; i++) {
        rb_filter *sweep;
        int n, st = rb_metrics_sweep(a->sweeps[i], &sweep, &n);
        if (st) return st;
        rb_filter *grown = realloc(*list, (*count + n) * sizeof **list);
        if (!grown) {
            free(sweep);
            return RB_ERR_RUNTIME;
        }
        *list = grown;
        memcpy(*list + *count, sweep, n * sizeof *sweep);
        *count += n;
        free(sweep);
    }
    return RB_OK;
}

static double seconds_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static int write_metric_rows(rb_metrics_ctx *ctx, const rb_filter *list, int count, FILE *fp)
{
    double t0 = seconds_now();
    rb_metrics_write_header(fp);
    for (int i = 0; i < count; i++) {
        rb_metrics m;
        int st = rb_metrics_compute(ctx, &list[i], &m);
        if (st) return st;
        rb_metrics_write_row(fp, &list[i], &m);
    }
    fprintf(stderr, "metrics: %d filter%s in %.2f s on %s\n", count, count == 1 ? "" : "s",
            seconds_now() - t0, ctx->cl->device_name);
    return RB_OK;
}

static int write_table1(rb_metrics_ctx *ctx, FILE *fp)
{
    int n, disagree = 0;
    const rb_table1_row *rows = rb_table1(&n);
    fputs("filter,radius,smoothing_paper,smoothing,smoothing_diff,postaliasing_paper,"
          "postaliasing,postaliasing_diff,agrees_to_printed_digits\n",
          fp);
    for (int i = 0; i < n; i++) {
        rb_filter f;
        rb_metrics m;
        int st;
        if ((st = rb_filter_parse(rows[i].spec, &f)) || (st = rb_metrics_compute(ctx, &f, &m)))
            return st;
        int agrees = rb_agrees_with_printed(m.smoothing, rows[i].smoothing) &&
                     rb_agrees_with_printed(m.postaliasing, rows[i].postaliasing);
        disagree += !agrees;
        rb_csv_field(fp, rows[i].spec);
        fputc(',', fp);
        rb_csv_number(fp, f.radius);
        fprintf(fp, ",%s,", rows[i].smoothing);
        rb_csv_number(fp, m.smoothing);
        fputc(',', fp);
        rb_csv_number(fp, m.smoothing - strtod(rows[i].smoothing, NULL));
        fprintf(fp, ",%s,", rows[i].postaliasing);
        rb_csv_number(fp, m.postaliasing);
        fputc(',', fp);
        rb_csv_number(fp, m.postaliasing - strtod(rows[i].postaliasing, NULL));
        fprintf(fp, ",%s\n", agrees ? "yes" : "no");
        if (!agrees)
            fprintf(stderr, "table1: %s: ours S=%.6f P=%.6f, printed S=%s P=%s: disagrees\n",
                    rows[i].spec, m.smoothing, m.postaliasing, rows[i].smoothing,
                    rows[i].postaliasing);
    }
    fprintf(stderr, "table1: %d of %d rows agree with the printed digits\n", n - disagree, n);
    return RB_OK;
}

static int write_trilinear_match(rb_metrics_ctx *ctx, FILE *fp)
{
    rb_filter tent, cubic;
    rb_metrics mt, mc;
    double B = 0.26, C = 0.1, p[RB_MAX_PARAMS];
    int st;
    rb_filter_parse("tent", &tent);
    if ((st = rb_metrics_compute(ctx, &tent, &mt)) ||
        (st = rb_metrics_match_cubic(ctx, mt.smoothing, mt.postaliasing, &B, &C)))
        return st;
    p[0] = B, p[1] = C;
    cubic = rb_filter_make(RB_FAMILY_CUBIC, p);
    if ((st = rb_metrics_compute(ctx, &cubic, &mc))) return st;
    rb_metrics_write_header(fp);
    rb_metrics_write_row(fp, &tent, &mt);
    rb_metrics_write_row(fp, &cubic, &mc);
    fprintf(stderr,
            "trilinear (S, P) = (%.6f, %.6f) = cubic (B, C) = (%.4f, %.4f); the paper says about "
            "(0.26, 0.1)\n",
            mt.smoothing, mt.postaliasing, B, C);
    return RB_OK;
}

static int cmd_metrics(int argc, char **argv)
{
    metrics_args a;
    int st = parse_metrics_args(argc, argv, &a), index, count = 0;
    if (st) return st < 0 ? RB_OK : st;
    rb_filter *list = NULL;
    rb_cl cl = {0};
    rb_output o = {0};
    rb_metrics_ctx ctx;
    rb_metrics_init(&ctx, &cl);
    ctx.grid = (int)a.grid;
    if (a.fp32) ctx.fp64 = 0;
    if ((st = rb_cl_device_index(a.device, &index)) || (st = collect_filters(&a, &list, &count)) ||
        (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_output_open(&o, a.output)))
        goto done;
    if (a.table1) st = write_table1(&ctx, o.fp);
    else if (a.match) st = write_trilinear_match(&ctx, o.fp);
    else st = write_metric_rows(&ctx, list, count, o.fp);
    if (st == RB_OK) st = rb_output_commit(&o);
done:
    if (o.fp) rb_output_abort(&o);
    rb_metrics_release(&ctx);
    rb_cl_close(&cl);
    free(list);
    return st;
}


static const char usage_render[] =
    "usage: reconbench render --filter SPEC [--volume SPEC] -o FILE.png [options]\n"
    "       reconbench render --paper-figures -o DIR [options]\n"
    "\n"
    "Ray-casts the isosurface f = iso of the reconstruction (or, with --filter exact, of the\n"
    "analytic signal): march at 0.1 sample spacing, bisection, shading with the exact\n"
    "gradient (Lambert + Blinn-Phong, light beside the eye). 8-bit grey PNG with tEXt chunks.\n"
    "\n"
    "  --filter SPEC      a filter of `reconbench list`, or exact\n"
    "  --volume SPEC      ml (default), cube[:...], raw:path=F,n=NX,NY,NZ,type=T (needs --iso)\n"
    "  --iso V            isovalue (default: the volume's, 0.5 for ml and cube)\n"
    "  --size WxH         image size (default 512x512)\n"
    "  --azimuth DEG      view azimuth about z (default 30)\n"
    "  --elevation DEG    view elevation, -89 to 89 (default 35)\n"
    "  --zoom Z           1 frames the volume's bounding sphere (default 1)\n"
    "  --edge MODE        zero (default) or clamp\n"
    "  --repeat R         time R renders after a warm-up; report on stderr\n"
    "  --paper-figures    write Figures 5, 8 and 9 of the paper into the folder given by -o\n"
    "  -o PATH            the PNG (or the folder, with --paper-figures)\n"
    "  --device N, --kernels DIR   as for probe\n";

typedef struct {
    const char *filter, *volume, *output, *device, *kernels, *edge, *iso;
    rb_camera camera;
    long repeat;
    int figures;
} render_args;

static int parse_real(const char *text, const char *flag, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno || !(v >= lo && v <= hi)) {
        rb_error("bad value '%s' for %s (expected a number from %g to %g)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

/* WxH, each 1..16384. */
static int parse_size(const char *text, int *w, int *h)
{
    long a, b;
    char *x = strchr(text, 'x'), first[32];
    if (!x || (size_t)(x - text) >= sizeof first) goto bad;
    memcpy(first, text, (size_t)(x - text));
    first[x - text] = '\0';
    char *end;
    errno = 0;
    a = strtol(first, &end, 10);
    if (end == first || *end || errno) goto bad;
    b = strtol(x + 1, &end, 10);
    if (end == x + 1 || *end || errno) goto bad;
    if (a < 1 || b < 1 || a > 16384 || b > 16384) goto bad;
    *w = (int)a;
    *h = (int)b;
    return RB_OK;
bad:
    rb_error("bad --size '%s' (expected WxH, each from 1 to 16384)", text);
    return RB_ERR_INPUT;
}

static int parse_render_args(int argc, char **argv, render_args *a)
{
    static const struct option opts[] = {
        {"filter", required_argument, 0, 'f'},  {"volume", required_argument, 0, 'v'},
        {"iso", required_argument, 0, 'i'},     {"size", required_argument, 0, 's'},
        {"azimuth", required_argument, 0, 'a'}, {"elevation", required_argument, 0, 'e'},
        {"zoom", required_argument, 0, 'z'},    {"edge", required_argument, 0, 'E'},
        {"repeat", required_argument, 0, 'n'},  {"paper-figures", no_argument, 0, 'P'},
        {"device", required_argument, 0, 'd'},  {"kernels", required_argument, 0, 'k'},
        {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
    int c;
    *a = (render_args){.volume = "ml", .edge = "zero", .camera = rb_camera_default()};
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        int st = RB_OK;
        switch (c) {
        case 'f':
            if (a->filter) return usage_error("render", "second --filter", optarg);
            a->filter = optarg;
            break;
        case 'v': a->volume = optarg; break;
        case 'i': a->iso = optarg; break;
        case 'o': a->output = optarg; break;
        case 'E': a->edge = optarg; break;
        case 'd': a->device = optarg; break;
        case 'k': a->kernels = optarg; break;
        case 'P': a->figures = 1; break;
        case 's': st = parse_size(optarg, &a->camera.width, &a->camera.height); break;
        case 'a': st = parse_real(optarg, "--azimuth", -3600, 3600, &a->camera.azimuth); break;
        case 'e': st = parse_real(optarg, "--elevation", -89, 89, &a->camera.elevation); break;
        case 'z': st = parse_real(optarg, "--zoom", 1e-3, 1e3, &a->camera.zoom); break;
        case 'n': st = parse_count(optarg, "--repeat", 1, 1000, &a->repeat); break;
        case 'h': fputs(usage_render, stdout); return -1;
        case ':': return usage_error("render", "missing value after", argv[optind - 1]);
        default: return usage_error("render", "unknown option", argv[optind - 1]);
        }
        if (st) return st;
    }
    if (optind < argc) return usage_error("render", "unexpected argument", argv[optind]);
    if (!a->output) return usage_error("render", "missing option", "-o");
    if (!a->figures && !a->filter) return usage_error("render", "missing option", "--filter");
    if (a->figures && a->filter)
        return usage_error("render", "--paper-figures chooses its own filters; drop", "--filter");
    if (strcmp(a->edge, "zero") && strcmp(a->edge, "clamp"))
        return usage_error("render", "bad --edge (allowed: zero, clamp)", a->edge);
    return RB_OK;
}

/* Parses filter and volume, loads the volume, fixes the isovalue. */
static int prepare_render(const char *filter_spec, const char *volume_spec, const char *iso,
                          rb_filter *filter, int *exact, rb_volume *v, double *iso_value)
{
    *exact = strcmp(filter_spec, "exact") == 0;
    if (!*exact && rb_filter_parse(filter_spec, filter)) return RB_ERR_INPUT;
    if (rb_volume_parse(volume_spec, v)) return RB_ERR_INPUT;
    if (*exact && !rb_volume_has_truth(v)) {
        rb_error("--filter exact needs a volume with an analytic signal (ml or cube), not '%s'",
                 volume_spec);
        return RB_ERR_INPUT;
    }
    *iso_value = v->iso;
    if (iso && parse_real(iso, "--iso", -1e30, 1e30, iso_value)) return RB_ERR_INPUT;
    if (isnan(*iso_value)) {
        rb_error("a raw volume has no default isovalue: give --iso V (in the file's units)");
        return RB_ERR_INPUT;
    }
    return rb_volume_load(v);
}

static void report_render_timing(const rb_cl *cl, const char *filter, const rb_camera *c,
                                  double *ms, int runs)
{
    qsort(ms, (size_t)runs, sizeof *ms, compare_double);
    double median = runs % 2 ? ms[runs / 2] : (ms[runs / 2 - 1] + ms[runs / 2]) / 2;
    fprintf(stderr, "render: %s, %dx%d: median %.1f ms (min %.1f, max %.1f) over %d runs on %s\n",
            filter, c->width, c->height, median, ms[0], ms[runs - 1], runs, cl->device_name);
}

/* One image: filter on volume into path. */
static int render_one(rb_cl *cl, const char *filter_spec, const char *volume_spec,
                      const render_args *a, const char *path)
{
    rb_filter filter;
    rb_volume v = {0};
    int exact, st;
    double iso, ms[1000];
    rb_pixel *pixels = NULL;
    if ((st = prepare_render(filter_spec, volume_spec, a->iso, &filter, &exact, &v, &iso)))
        goto done;
    rb_render_job job = {&v, exact ? NULL : &filter,
                         strcmp(a->edge, "clamp") ? RB_EDGE_ZERO : RB_EDGE_CLAMP, iso, a->camera};
    size_t count = (size_t)a->camera.width * a->camera.height;
    if (!(pixels = malloc(count * sizeof *pixels))) {
        rb_error("out of memory for a %dx%d image", a->camera.width, a->camera.height);
        st = RB_ERR_RUNTIME;
        goto done;
    }
    if ((st = rb_render(cl, &job, pixels, (int)a->repeat, ms)) ||
        (st = rb_render_write_png(path, &job, pixels)))
        goto done;
    if (a->repeat) report_render_timing(cl, filter_spec, &a->camera, ms, (int)a->repeat);
done:
    rb_volume_free(&v);
    free(pixels);
    return st;
}

/* The paper's Figures 5, 8 and 9 (§6.2, §7), by name. */
static const struct {
    const char *file, *filter, *volume;
    double zoom; /* times the camera's: the cube fills half the lattice box */
} paper_figures[] = {
    {"fig5-exact.png", "exact", "ml", 1},
    {"fig9a-bspline.png", "bspline", "ml", 1},
    {"fig9b-catmull-rom.png", "catmull-rom", "ml", 1},
    {"fig9c-cubic-0.5-0.85.png", "cubic:B=0.5,C=0.85", "ml", 1},
    {"fig9d-tent.png", "tent", "ml", 1},
    {"fig9e-cubic-0.26-0.1.png", "cubic:B=0.26,C=0.1", "ml", 1},
    {"fig9f-wsinc-4.78.png", "wsinc:r=4.78", "ml", 1},
    {"fig9f-wsinc-4.28.png", "wsinc:r=4.28", "ml", 1},
    {"fig8-cube-bspline.png", "bspline", "cube", 2.2},
    {"fig8-cube-cubic-0-1.png", "cubic:B=0,C=1", "cube", 2.2},
};

static int render_figures(rb_cl *cl, const render_args *a)
{
    struct stat st_dir;
    if (stat(a->output, &st_dir) != 0 || !S_ISDIR(st_dir.st_mode)) {
        rb_error("--paper-figures writes into a folder: '%s' is not one", a->output);
        return RB_ERR_INPUT;
    }
    double t0 = seconds_now();
    int n = (int)RB_COUNT(paper_figures);
    for (int i = 0; i < n; i++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", a->output, paper_figures[i].file);
        fprintf(stderr, "render %d/%d: %s (%s on %s), %.1f s elapsed\n", i + 1, n,
                paper_figures[i].file, paper_figures[i].filter, paper_figures[i].volume,
                seconds_now() - t0);
        render_args fig = *a;
        fig.camera.zoom *= paper_figures[i].zoom;
        int st = render_one(cl, paper_figures[i].filter, paper_figures[i].volume, &fig, path);
        if (st) return st;
    }
    fprintf(stderr, "render: %d figures in %.1f s\n", n, seconds_now() - t0);
    return RB_OK;
}

static int cmd_render(int argc, char **argv)
{
    render_args a;
    int st = parse_render_args(argc, argv, &a), index;
    if (st) return st < 0 ? RB_OK : st;
    rb_cl cl = {0};
    if ((st = rb_cl_device_index(a.device, &index))) return st;
    if (!a.figures) {
        /* check the inputs before the device is opened */
        rb_filter f;
        rb_volume v;
        if (strcmp(a.filter, "exact") && rb_filter_parse(a.filter, &f)) return RB_ERR_INPUT;
        if (rb_volume_parse(a.volume, &v)) return RB_ERR_INPUT;
    }
    if ((st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels)))) return st;
    st = a.figures ? render_figures(&cl, &a) : render_one(&cl, a.filter, a.volume, &a, a.output);
    rb_cl_close(&cl);
    return st;
}

static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
} commands[] = {
    {"list", cmd_list},   {"devices", cmd_devices}, {"metrics", cmd_metrics},
    {"probe", cmd_probe}, {"render", cmd_render}};

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage_main, argc < 2 ? stderr : stdout);
        return argc < 2 ? RB_ERR_INPUT : RB_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("reconbench %s\n", RB_VERSION);
        return RB_OK;
    }
    for (size_t i = 0; i < RB_COUNT(commands); i++)
        if (strcmp(argv[1], commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
    rb_error("unknown command '%s' (commands: list, devices, metrics, probe, render; see reconbench --help)",
             argv[1]);
    return RB_ERR_INPUT;
}
