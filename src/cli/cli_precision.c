/* reconbench precision (issue 17): the samples' storage against lattice and filter,
 * precision.csv and the Pareto front's images. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "io/csv.h"
#include "jobs/precision.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_precision[] =
    "usage: reconbench precision [--filter SPEC]... [--sweep NAME]... [--sizes LO:HI:STEP]\n"
    "                            [--storage KIND]... [--box B] [--points N]\n"
    "                            [--surface-points N] [--seed S] [--size WxH] [--images DIR]\n"
    "                            [-o FILE] [--device N] [--kernels DIR]\n"
    "\n"
    "How the samples' storage trades against lattice and filter: the ml signal on lattices of n\n"
    "per axis (ml:n=N, same box), its samples stored and decoded in each way, reconstructed by\n"
    "each filter and measured against the truth, as precision.csv (its\n"
    "columns: reconbench columns, results/COLUMNS.md; bits_per_sample measured from the\n"
    "encoder's output, total_bits = bits_per_sample n^3).\n"
    "\n"
    "  --sizes LO:HI:STEP  lattice sizes (default 20:80:4, the lattice study's)\n"
    "  --storage KIND      a storage (repeatable; as for probe: f32, u16, u8, zfp:rate=R,\n"
    "                      zfp:accuracy=T, zfp:precision=P, zfp:reversible); default f32, u16,\n"
    "                      u8, zfp:rate=1,2,4,8,16, zfp:accuracy=0.1,0.01,...,1e-05\n"
    "  --box B             every measure in |x|,|y|,|z| <= B (default 0.4, as lattice)\n"
    "  --points N          seeded value points: value and gradient RMS (default 65536)\n"
    "  --surface-points N  seeded points on the true isosurface: mean angle (default 16384)\n"
    "  --seed S            their seed (default 1)\n"
    "  --size WxH          renders compared with the exact one: image_rms (default 128x128)\n"
    "  --images DIR        the rows on the Pareto front of (total_bits, rms_error) rendered\n"
    "                      at 256x256 into DIR/precision-FILTER-nN-STORAGE.png (characters\n"
    "                      other than A-Z a-z 0-9 . _ of the specs written as -)\n"
    "  -o FILE             output CSV (default stdout)\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels;
    rb_precision_options opt;
    int storages_given;
} precision_args;

/* The first --storage replaces the default list; later ones add to it. */
static int add_storage(const char *text, precision_args *a)
{
    if (!a->storages_given++) a->opt.nstorages = 0;
    if (a->opt.nstorages == RB_PRECISION_MAX_STORAGES) {
        rb_error("--storage '%s': at most %d storages", text, RB_PRECISION_MAX_STORAGES);
        return RB_ERR_INPUT;
    }
    return rb_storage_parse(text, &a->opt.storages[a->opt.nstorages++]);
}

static int take_precision_option(int c, const char *arg, void *args)
{
    precision_args *a = args;
    rb_precision_options *o = &a->opt;
    switch (c) {
    case 'n': return parse_sizes(arg, &o->n_lo, &o->n_hi, &o->n_step);
    case 's': return add_storage(arg, a);
    case 'p': return parse_amount(arg, "--points", 1, 1L << 24, &o->quality.value_points);
    case 'S': return parse_amount(arg, "--surface-points", 1, 1L << 22, &o->quality.surface_points);
    case 'i': o->images = arg; return RB_OK;
    }
    return RB_OK;
}

static int parse_precision_args(int argc, char **argv, precision_args *a)
{
    static const struct option own[] = {
        {"sizes", required_argument, 0, 'n'},  {"storage", required_argument, 0, 's'},
        {"points", required_argument, 0, 'p'}, {"surface-points", required_argument, 0, 'S'},
        {"images", required_argument, 0, 'i'}, {0, 0, 0, 0}};
    static const cli_command command = {"precision", usage_precision, own, take_precision_option};
    memset(a, 0, sizeof *a);
    a->opt = rb_precision_defaults();
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filters = &a->set, .box = &a->opt.quality.box,
                               .seed = &a->opt.quality.seed, .image = &a->opt.quality.camera};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (a->set.nfilters + a->set.nsweeps == 0)
        return usage_error("precision", "missing option", "--filter");
    return RB_OK;
}

int cmd_precision(int argc, char **argv)
{
    precision_args a;
    int st = parse_precision_args(argc, argv, &a);
    if (st) return st;
    cli_session s;
    if (!(st = cli_session_begin(&s, &a.set, a.device)) &&
        !(st = cli_session_open(&s, a.kernels, a.output))) {
        rb_precision_write_header(s.out.fp);
        if (!(st = rb_precision_study(&s.cl, s.filters, s.count, &a.opt, s.out.fp)))
            st = rb_output_commit(&s.out);
    }
    cli_session_end(&s);
    return st;
}
