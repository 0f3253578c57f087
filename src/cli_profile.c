/* reconbench profile: the filters' 1D profiles (the per-axis weight of a separable filter,
 * the radial profile of a spherical one) and their derivatives, to plot them (Figure 4). */
#include "cli.h"
#include "commands.h"
#include "common.h"
#include "csv.h"
#include "filters.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_profile[] =
    "usage: reconbench profile [--filter SPEC]... [--sweep NAME]... [--step S] [-o FILE]\n"
    "\n"
    "Each filter's normalised profile h and its derivative at steps of S samples (default\n"
    "1/64) over its support: [c - r, c + r] for a separable filter (the per-axis weight),\n"
    "[0, r] for a spherical one (the radial profile). As CSV:\n"
    "filter,symmetry,x,value,derivative\n";

typedef struct {
    cli_filters set;
    const char *output;
    double step;
} profile_args;

static int parse_profile_args(int argc, char **argv, profile_args *a)
{
    static const struct option opts[] = {
        {"filter", required_argument, 0, 'f'}, {"sweep", required_argument, 0, 's'},
        {"step", required_argument, 0, 't'},   {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    int c;
    memset(a, 0, sizeof *a);
    a->step = 1.0 / 64;
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        int st = RB_OK;
        switch (c) {
        case 'f': st = cli_add_filter(&a->set, "profile", optarg); break;
        case 's': st = cli_add_sweep(&a->set, "profile", optarg); break;
        case 't': st = parse_real(optarg, "--step", 1e-4, 1, &a->step); break;
        case 'o': a->output = optarg; break;
        case 'h': fputs(usage_profile, stdout); return RB_HELP_SHOWN;
        case ':': return usage_error("profile", "missing value after", argv[optind - 1]);
        default: return usage_error("profile", "unknown option", argv[optind - 1]);
        }
        if (st) return st;
    }
    if (optind < argc) return usage_error("profile", "unexpected argument", argv[optind]);
    if (a->set.nfilters + a->set.nsweeps == 0)
        return usage_error("profile", "missing option", "--filter");
    return RB_OK;
}

static void write_profile(FILE *fp, const rb_filter *f, double step)
{
    char name[256];
    int spherical = rb_family_symmetry(f->family) == RB_SPHERICAL;
    double lo = spherical ? 0 : f->center - f->radius, hi = f->center + f->radius;
    rb_filter_format(f, name, sizeof name);
    long points = (long)((hi - lo) / step + 1e-9);
    for (long i = 0; i <= points; i++) {
        double x = lo + i * step, dw, w = rb_filter_weight(f, x, &dw);
        rb_csv_field(fp, name);
        fprintf(fp, ",%s,", spherical ? "spherical" : "separable");
        rb_csv_number(fp, x);
        fputc(',', fp);
        rb_csv_number(fp, w);
        fputc(',', fp);
        rb_csv_number(fp, dw);
        fputc('\n', fp);
    }
}

int cmd_profile(int argc, char **argv)
{
    profile_args a;
    int st = parse_profile_args(argc, argv, &a), count = 0;
    if (st) return st;
    rb_filter *list = NULL;
    rb_output o = {0};
    if (!(st = collect_filters(&a.set, &list, &count)) && !(st = rb_output_open(&o, a.output))) {
        fputs("filter,symmetry,x,value,derivative\n", o.fp);
        for (int i = 0; i < count; i++) write_profile(o.fp, &list[i], a.step);
        st = rb_output_commit(&o);
    }
    if (o.fp) rb_output_abort(&o);
    free(list);
    return st;
}
