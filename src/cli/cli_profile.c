/* reconbench profile: the filters' 1D profiles (the per-axis weight of a separable filter,
 * the radial profile of a spherical one) and their derivatives, to plot them (Figure 4). */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "catalogue/catalogue.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_profile[] =
    "usage: reconbench profile [--filter SPEC]... [--sweep NAME]... [--step S] [-o FILE]\n"
    "\n"
    "Each filter's normalised profile h and its derivative at steps of S samples (default\n"
    "1/64) over its support: [c - r, c + r] for a separable filter (the per-axis weight),\n"
    "[0, r] for a spherical one (the radial profile). As profiles.csv\n"
    "(its columns: reconbench columns, results/COLUMNS.md).\n";

typedef struct {
    cli_filters set;
    const char *output;
    double step;
} profile_args;

/* profile's own option: the step. */
static int take_profile_option(int c, const char *arg, void *args)
{
    profile_args *a = args;
    if (c == 't') return parse_real(arg, "--step", 1e-4, 1, &a->step);
    return RB_OK;
}

static int parse_profile_args(int argc, char **argv, profile_args *a)
{
    static const struct option own[] = {{"step", required_argument, 0, 't'}, {0, 0, 0, 0}};
    static const cli_command command = {"profile", usage_profile, own, take_profile_option};
    memset(a, 0, sizeof *a);
    a->step = 1.0 / 64;
    const cli_places places = {.output = &a->output, .filters = &a->set};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (a->set.nfilters + a->set.nsweeps == 0)
        return usage_error("profile", "missing option", "--filter");
    return RB_OK;
}

static void write_profile(FILE *fp, const rb_filter *f, double step)
{
    int spherical = rb_family_symmetry(f->family) == RB_SPHERICAL;
    double lo = spherical ? 0 : f->center - f->radius, hi = f->center + f->radius;
    long points = (long)((hi - lo) / step + 1e-9);
    for (long i = 0; i <= points; i++) {
        double x = lo + i * step, dw, w = rb_filter_weight(f, x, &dw);
        rb_filter_write_columns(fp, f);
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
    if (!(st = collect_filters(&a.set, &list, &count)))
        for (int i = 0; i < count && !st; i++)
            if (rb_family_symmetry(list[i].family) == RB_BOX) {
                char spec[256];
                rb_filter_format(&list[i], spec, sizeof spec);
                rb_error("profile: '%s' is a 3D weight on its lattice, with no 1D profile "
                         "(allowed: separable and spherical filters)", spec);
                st = RB_ERR_INPUT;
            }
    if (!st && !(st = rb_output_open(&o, a.output))) {
        rb_columns_write_header(o.fp, RB_TABLE_PROFILES);
        for (int i = 0; i < count; i++) write_profile(o.fp, &list[i], a.step);
        st = rb_output_commit(&o);
    }
    if (o.fp) rb_output_abort(&o);
    free(list);
    return st;
}
