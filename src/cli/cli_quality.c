/* reconbench quality (SPEC §7, §9): error of reconstructions against the true signal. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "io/csv.h"
#include "jobs/quality.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_quality[] =
    "usage: reconbench quality [--filter SPEC]... [--sweep NAME]... [--volume ml[:...]]\n"
    "                          [--box B] [--points N] [--surface-points N] [--seed S]\n"
    "                          [--gradient exact|central|lattice] [--storage KIND]\n"
    "                          [--size WxH] [-o FILE] [--device N] [--kernels DIR]\n"
    "\n"
    "How far each reconstruction is from the signal it came from, as quality.csv\n"
    "(its columns: reconbench columns, results/COLUMNS.md)\n"
    "\n"
    "  --filter SPEC       a filter, or exact (repeatable)\n"
    "  --sweep NAME        as for metrics (named, catalogue, ...)\n"
    "  --volume SPEC       an ml volume (default ml)\n"
    "  --box B             interior box |x|,|y|,|z| <= B for every measure (default 0.7)\n"
    "  --points N          seeded value points in the box (default 1048576)\n"
    "  --surface-points N  seeded points on the true isosurface in the box (default 65536)\n"
    "  --seed S            seed of both point sets (default 1)\n"
    "  --gradient MODE     how the gradients (angles, shading) are computed: exact (default),\n"
    "                      central or lattice (as for probe); the gradient column says which\n"
    "  --storage KIND      the samples as stored (as for probe: f32, u16, u8, zfp:...); the\n"
    "                      storage and bits_per_sample columns say which and what it cost\n"
    "  --size WxH          renders compared with the exact render (default 256x256; default\n"
    "                      view); over pixels whose true hit lies in the box\n"
    "  -o FILE             output CSV (default stdout)\n";

typedef struct {
    cli_filters set;
    const char *output, *device, *kernels;
    int gradient;
    rb_storage storage;
} quality_args;

/* quality's own options: how many points of each kind (args: the rb_quality_options). */
static int take_quality_option(int c, const char *arg, void *args)
{
    rb_quality_options *q = args;
    switch (c) {
    case 'p': return parse_amount(arg, "--points", 1, 1L << 26, &q->value_points);
    case 'S': return parse_amount(arg, "--surface-points", 1, 1L << 24, &q->surface_points);
    }
    return RB_OK;
}

static int parse_quality_args(int argc, char **argv, quality_args *m, const char **volume,
                              rb_quality_options *q)
{
    static const struct option own[] = {
        {"points", required_argument, 0, 'p'}, {"surface-points", required_argument, 0, 'S'},
        {0, 0, 0, 0}};
    static const cli_command command = {"quality", usage_quality, own, take_quality_option};
    memset(m, 0, sizeof *m);
    *volume = "ml";
    *q = rb_quality_defaults();
    const cli_places places = {.output = &m->output, .device = &m->device, .kernels = &m->kernels,
                               .filters = &m->set, .volume = volume, .seed = &q->seed,
                               .gradient = &m->gradient, .storage = &m->storage,
                               .image = &q->camera, .box = &q->box};
    int st = cli_parse_options(argc, argv, &command, &places, q);
    if (st) return st;
    if (m->set.nfilters + m->set.nsweeps == 0) return usage_error("quality", "missing option", "--filter");
    return RB_OK;
}

/* --filter exact is allowed here: it is measured against itself (all zero). Takes it out of
 * the set, returning where it was (-1: not there). */
static int take_exact(cli_filters *set)
{
    for (int i = 0; i < set->nfilters; i++) {
        if (strcmp(set->filters[i], "exact") != 0) continue;
        memmove(set->filters + i, set->filters + i + 1,
                (set->nfilters - i - 1) * sizeof *set->filters);
        set->nfilters--;
        return i;
    }
    return -1;
}

int cmd_quality(int argc, char **argv)
{
    quality_args a;
    rb_quality_options opt;
    const char *volume;
    int st = parse_quality_args(argc, argv, &a, &volume, &opt);
    if (st) return st;
    int exact_at = take_exact(&a.set);
    cli_session s;
    rb_volume v = {0};
    rb_quality_ctx ctx = {0};
    if ((st = cli_session_begin(&s, &a.set, a.device))) goto done;
    if (rb_volume_parse(volume, &v)) { st = RB_ERR_INPUT; goto done; }
    if (v.kind != RB_VOLUME_ML) {
        rb_error("quality needs an ml volume (with its analytic signal), not '%s'", volume);
        st = RB_ERR_INPUT;
        goto done;
    }
    double t0 = rb_seconds(), bits;
    if ((st = rb_volume_load(&v)) || (st = cli_store_samples(&a.storage, &v, &bits)) ||
        (st = cli_session_open(&s, a.kernels, a.output)) ||
        (st = rb_quality_init(&ctx, &s.cl, &v, &opt)))
        goto done;
    rb_quality_write_header(s.out.fp);
    int total = s.count + (exact_at >= 0);
    for (int i = 0, row = 0; i < s.count || (exact_at >= 0 && row < total); row++) {
        const rb_filter *f = row == exact_at ? NULL : &s.filters[i++];
        char name[256];
        rb_reconstruction r;
        rb_quality q;
        if ((st = rb_reconstruction_make(&r, &v, f, RB_EDGE_ZERO))) goto done;
        if ((st = rb_reconstruction_set_gradient(&r, a.gradient))) {
            rb_reconstruction_release(&r);
            goto done;
        }
        rb_reconstruction_name(&r, name, sizeof name);
        fprintf(stderr, "quality %d/%d: %s, %.1f s elapsed\n", row + 1, total, name,
                rb_seconds() - t0);
        st = rb_quality_measure(&ctx, &r, &q);
        rb_reconstruction_release(&r);
        if (st) goto done;
        rb_quality_write_row(s.out.fp, f, &v, a.gradient, &a.storage, bits, &q);
    }
    st = rb_output_commit(&s.out);
done:
    rb_quality_release(&ctx);
    cli_session_end(&s);
    rb_volume_free(&v);
    return st;
}
