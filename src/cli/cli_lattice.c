/* reconbench lattice (SPEC §12): the sparse-lattice study, lattice.csv. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "io/csv.h"
#include "jobs/lattice.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_lattice[] =
    "usage: reconbench lattice [--filter SPEC]... [--sweep NAME]... [--sizes LO:HI:STEP]\n"
    "                          [--box B] [--points N] [--seed S] [--storage KIND] [-o FILE]\n"
    "                          [--device N] [--kernels DIR]\n"
    "\n"
    "Error of each reconstruction against the true signal as the ml lattice gets sparser:\n"
    "the same signal sampled with n per axis (ml:n=N, same box) for each N, value and\n"
    "gradient error at seeded points, the gradient's angle at an eighth as many seeded\n"
    "points of the true isosurface, as lattice.csv (its columns: reconbench columns,\n"
    "results/COLUMNS.md)\n"
    "\n"
    "  --sizes LO:HI:STEP  lattice sizes (default 20:80:4; 4 <= LO <= HI <= 256)\n"
    "  --box B             error points in |x|,|y|,|z| <= B (default 0.4: no filter up to\n"
    "                      r = 4.78 reaches the zero padding from there, even at n = 20)\n"
    "  --points N          seeded uniform points in the box (default 262144)\n"
    "  --seed S            their seed (default 1)\n"
    "  --storage KIND      each lattice's samples stored as f32 (default), u16, u8, or by ZFP\n"
    "                      (zfp:rate=R, accuracy=T, precision=P, reversible) and decoded\n"
    "  -o FILE             output CSV (default stdout)\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels;
    rb_lattice_options opt;
} lattice_args;

/* lattice's own options: the lattice sizes and the error points. */
static int take_lattice_option(int c, const char *arg, void *args)
{
    lattice_args *a = args;
    switch (c) {
    case 'n': return parse_sizes(arg, &a->opt.n_lo, &a->opt.n_hi, &a->opt.n_step);
    case 'p': return parse_amount(arg, "--points", 1, 1L << 24, &a->opt.points);
    }
    return RB_OK;
}

static int parse_lattice_args(int argc, char **argv, lattice_args *a)
{
    static const struct option own[] = {
        {"sizes", required_argument, 0, 'n'}, {"points", required_argument, 0, 'p'}, {0, 0, 0, 0}};
    static const cli_command command = {"lattice", usage_lattice, own, take_lattice_option};
    memset(a, 0, sizeof *a);
    a->opt = rb_lattice_defaults();
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filters = &a->set, .box = &a->opt.box, .seed = &a->opt.seed,
                               .storage = &a->opt.storage};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (a->set.nfilters + a->set.nsweeps == 0) return usage_error("lattice", "missing option", "--filter");
    return RB_OK;
}

int cmd_lattice(int argc, char **argv)
{
    lattice_args a;
    int st = parse_lattice_args(argc, argv, &a);
    if (st) return st;
    cli_session s;
    if (!(st = cli_session_begin(&s, &a.set, a.device)) &&
        !(st = cli_session_open(&s, a.kernels, a.output))) {
        rb_lattice_write_header(s.out.fp);
        if (!(st = rb_lattice_study(&s.cl, s.filters, s.count, &a.opt, s.out.fp)))
            st = rb_output_commit(&s.out);
    }
    cli_session_end(&s);
    return st;
}
