/* reconbench metrics (SPEC §4, §9): smoothing, postaliasing, overshoot, ripple; Table 1. */
#include "cli/cli.h"
#include "catalogue/lattice.h"
#include "cli/commands.h"
#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "catalogue/sweeps.h"
#include "jobs/metrics.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_metrics[] =
    "usage: reconbench metrics [--filter SPEC]... [--sweep NAME]... [-o FILE]\n"
    "       reconbench metrics --table1 [-o FILE]\n"
    "       reconbench metrics --match-trilinear [-o FILE]\n"
    "       common: [--grid N] [--fp32] [--device N] [--kernels DIR]\n"
    "\n"
    "Smoothing S, postaliasing P and overshoot O (paper section 5) and the sample-frequency\n"
    "ripple |h^| at (1,0,0), (1,1,0), (1,1,1), as metrics.csv (its columns: reconbench\n"
    "columns, results/COLUMNS.md); sweep: the --sweep a row came from, or filter\n"
    "\n"
    "  --filter SPEC      a filter of `reconbench list` (repeatable)\n"
    "  --sweep NAME       a named list of filters, as `reconbench list` ends: cubic-mesh,\n"
    "                     wsinc, table1, named, catalogue, lattices, modern (repeatable)\n"
    "  --table1           Table 1 of the paper: printed values beside ours, the difference,\n"
    "                     and whether ours rounds to the printed digits\n"
    "  --match-trilinear  the cubic (B, C) whose (S, P) equal trilinear's (paper: ~(0.26, 0.1))\n"
    "  --grid N           frequency nodes per half axis (multiple of 16; default by radius);\n"
    "                     a lattice family: min(N, 32) an axis of its region's tetrahedra\n"
    "  --fp32             single-precision kernels even where the device has fp64 (they\n"
    "                     are used anyway on devices without cl_khr_fp64)\n"
    "  -o FILE            output CSV (default stdout)\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels;
    int table1, match, fp32;
    long grid;
} metrics_args;

/* metrics' own options: the modes other than a filter list, the grid, the precision. */
static int take_metrics_option(int c, const char *arg, void *args)
{
    metrics_args *a = args;
    switch (c) {
    case 't': a->table1 = 1; return RB_OK;
    case 'm': a->match = 1; return RB_OK;
    case '3': a->fp32 = 1; return RB_OK;
    case 'g':
        if (parse_count(arg, "--grid", 16, 1024, &a->grid)) return RB_ERR_INPUT;
        if (a->grid % 16) return usage_error("metrics", "--grid must be a multiple of 16, not", arg);
        return RB_OK;
    }
    return RB_OK;
}

static int parse_metrics_args(int argc, char **argv, metrics_args *a)
{
    static const struct option own[] = {
        {"table1", no_argument, 0, 't'},     {"match-trilinear", no_argument, 0, 'm'},
        {"grid", required_argument, 0, 'g'}, {"fp32", no_argument, 0, '3'},
        {0, 0, 0, 0}};
    static const cli_command command = {"metrics", usage_metrics, own, take_metrics_option};
    memset(a, 0, sizeof *a);
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filters = &a->set};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    int modes = (a->set.nfilters + a->set.nsweeps > 0) + a->table1 + a->match;
    if (modes == 0) return usage_error("metrics", "nothing to do: give", "--filter, --sweep, --table1 or --match-trilinear");
    if (modes > 1)
        return usage_error("metrics", "combine --filter/--sweep, --table1 and --match-trilinear?",
                           "use one at a time");
    return RB_OK;
}

/* The sweep column of each filter of the set (count of them): "filter" for a --filter (they
 * come first), else the --sweep it came from, in collect_filters' order. */
static void sweep_names(const cli_filters *set, int count, const char **names)
{
    int i = 0;
    for (; i < set->nfilters && i < count; i++) names[i] = "filter";
    for (int k = 0; k < set->nsweeps; k++) {
        rb_filter *sweep;
        int n;
        if (rb_sweep(set->sweeps[k], &sweep, &n)) n = 0;
        free(sweep);
        for (int j = 0; j < n && i < count; j++) names[i++] = set->sweeps[k];
    }
    for (; i < count; i++) names[i] = "";
}

static int write_metric_rows(rb_metrics_ctx *ctx, const cli_filters *set, const rb_filter *list,
                             int count, FILE *fp)
{
    double t0 = rb_seconds();
    const char **sweep = malloc((count ? count : 1) * sizeof *sweep);
    if (!sweep) return rb_no_memory("the sweep names");
    sweep_names(set, count, sweep);
    rb_metrics_write_header(fp);
    for (int i = 0; i < count; i++) {
        rb_metrics m;
        int st = rb_metrics_compute(ctx, &list[i], &m);
        if (st) {
            free(sweep);
            return st;
        }
        rb_metrics_write_row(fp, &list[i], sweep[i], &m);
    }
    free(sweep);
    fprintf(stderr, "metrics: %d filter%s in %.2f s on %s\n", count, count == 1 ? "" : "s",
            rb_seconds() - t0, ctx->cl->device_name);
    return RB_OK;
}

static int write_table1(rb_metrics_ctx *ctx, FILE *fp)
{
    int n, disagree = 0;
    const rb_table1_row *rows = rb_table1(&n);
    rb_columns_write_header(fp, RB_TABLE_TABLE1);
    for (int i = 0; i < n; i++) {
        rb_filter f;
        rb_metrics m;
        int st;
        if ((st = rb_filter_parse(rows[i].spec, &f)) || (st = rb_metrics_compute(ctx, &f, &m)))
            return st;
        int agrees = rb_agrees_with_printed(m.smoothing, rows[i].smoothing) &&
                     rb_agrees_with_printed(m.postaliasing, rows[i].postaliasing);
        disagree += !agrees;
        rb_filter_write_columns(fp, &f);
        fputc(',', fp);
        rb_csv_number(fp, f.radius);
        fprintf(fp, ",%s,", rows[i].smoothing);
        rb_csv_rounded(fp, m.smoothing, m.places);
        fputc(',', fp);
        rb_csv_rounded(fp, m.smoothing - strtod(rows[i].smoothing, NULL), m.places);
        fprintf(fp, ",%s,", rows[i].postaliasing);
        rb_csv_rounded(fp, m.postaliasing, m.places);
        fputc(',', fp);
        rb_csv_rounded(fp, m.postaliasing - strtod(rows[i].postaliasing, NULL), m.places);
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
    cubic = rb_filter_make(rb_family_find("cubic"), p);
    if ((st = rb_metrics_compute(ctx, &cubic, &mc))) return st;
    rb_metrics_write_header(fp);
    rb_metrics_write_row(fp, &tent, "match-trilinear", &mt);
    rb_metrics_write_row(fp, &cubic, "match-trilinear", &mc);
    fprintf(stderr,
            "trilinear (S, P) = (%.6f, %.6f) = cubic (B, C) = (%.4f, %.4f); the paper says about "
            "(0.26, 0.1)\n",
            mt.smoothing, mt.postaliasing, B, C);
    return RB_OK;
}

/* The texture unit's weights (weights=8bit, emulated) depend on where a point lies between the
 * samples, so no shift-invariant filter, and no transform, stands for them; weights=texture is
 * the exact filter on an ideal texture unit, and what a real one does is for quality. */
static int refuse_fetched(const rb_filter *filters, int count)
{
    for (int i = 0; i < count; i++)
        if (!rb_filter_weights_exact(&filters[i])) {
            char spec[256];
            rb_filter_format(&filters[i], spec, sizeof spec);
            rb_error("metrics: '%s' has no transform (the texture unit's weights depend on each "
                     "point's fractions: not a shift-invariant filter); measure it with quality, "
                     "lattice or precision",
                     spec);
            return RB_ERR_INPUT;
        }
    return RB_OK;
}

int cmd_metrics(int argc, char **argv)
{
    metrics_args a;
    int st = parse_metrics_args(argc, argv, &a);
    if (st) return st;
    cli_session s;
    rb_metrics_ctx ctx;
    rb_metrics_init(&ctx, &s.cl);
    ctx.grid = (int)a.grid;
    if (a.fp32) ctx.fp64 = 0;
    if (!(st = cli_session_begin(&s, &a.set, a.device)) &&
        !(st = refuse_fetched(s.filters, s.count)) &&
        !(st = cli_session_open(&s, a.kernels, a.output))) {
        FILE *fp = s.out.fp;
        if (a.table1) st = write_table1(&ctx, fp);
        else if (a.match) st = write_trilinear_match(&ctx, fp);
        else st = write_metric_rows(&ctx, &a.set, s.filters, s.count, fp);
        if (st == RB_OK) st = rb_output_commit(&s.out);
    }
    cli_session_end(&s);
    return st;
}
