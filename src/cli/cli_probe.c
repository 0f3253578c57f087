/* reconbench probe (SPEC §9): value and exact gradient at given points. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "config.h"
#include "io/csv.h"
#include "jobs/probe.h"

#include <stdlib.h>
#include <string.h>

static const char usage_probe[] =
    "usage: reconbench probe --filter SPEC [--volume SPEC] (--points FILE | --random N)\n"
    "                        [--seed S] [--edge zero|clamp] [--gradient MODE]\n"
    "                        [--storage KIND] [--device-type f32|stored] [-o FILE]\n"
    "                        [--repeat R]\n"
    "                        [--device N] [--kernels DIR]\n"
    "\n"
    "Evaluates the reconstruction of the volume's samples by the filter (or, with\n"
    "--filter exact, the volume's analytic signal) and its exact gradient at each point.\n"
    "\n"
    "  --filter SPEC    a filter of `reconbench list`, or exact\n"
    "  --volume SPEC    ml[:n=40,fm=6,alpha=0.25,layout=cell|endpoints|corner,\n"
    "                   lattice=cc|bcc|fcc] (default ml),\n"
    "                   cube[:n=40,side=1], raw:path=F,n=NX,NY,NZ,type=u8|u16|f32,\n"
    "                   nrrd:path=F (NRRD: its sizes, type, spacings and axis mins)\n"
    "  --points FILE    CSV with header x,y,z (world coordinates, box [-1,1]^3)\n"
    "  --random N       N seeded uniform random points in [-1,1]^3 instead (--seed, default 1)\n"
    "  --edge MODE      samples outside the lattice: zero (default) or clamp\n"
    "  --storage KIND   the samples as stored: f32 (default), u16, u8 (the volume's range\n"
    "                   in 2^16 - 1 or 255 steps), zfp:rate=R, zfp:accuracy=T,\n"
    "                   zfp:precision=P or zfp:reversible (libzfp); bits a sample on stderr\n"
    "  --device-type T  f32 (default): the device reads floats; stored: with --storage u16 or\n"
    "                   u8 it reads the stored integers (lo + step q each)\n"
    "  --gradient MODE  exact (the derivative filter, default), central (differences of the\n"
    "                   reconstruction at +-1/2 sample) or lattice (central differences of the\n"
    "                   samples, reconstructed with the filter)\n"
    "  -o FILE          output CSV x,y,z,value,grad_x,grad_y,grad_z (default stdout)\n"
    "  --repeat R       time R kernel runs after a warm-up; report on stderr\n"
    "  --device N       device index from `reconbench devices` (or RECONBENCH_DEVICE)\n"
    "  --kernels DIR    kernel folder (or RECONBENCH_KERNELS; default " RB_KERNELS_DIR ")\n";

typedef struct {
    const char *filter, *volume, *points, *output, *device, *kernels;
    int edge, gradient, device_type;
    rb_storage storage;
    long random, repeat;
    unsigned long long seed;
} probe_args;

/* probe's own options: where the points come from. */
static int take_probe_option(int c, const char *arg, void *args)
{
    probe_args *a = args;
    switch (c) {
    case 'p': a->points = arg; return RB_OK;
    case 'r': return parse_count(arg, "--random", 1, 1L << 30, &a->random);
    }
    return RB_OK;
}

static int parse_probe_args(int argc, char **argv, probe_args *a)
{
    static const struct option own[] = {
        {"points", required_argument, 0, 'p'}, {"random", required_argument, 0, 'r'}, {0, 0, 0, 0}};
    static const cli_command command = {"probe", usage_probe, own, take_probe_option};
    *a = (probe_args){.volume = "ml", .edge = RB_EDGE_ZERO, .seed = 1};
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filter = &a->filter, .volume = &a->volume, .edge = &a->edge,
                               .gradient = &a->gradient, .storage = &a->storage,
                               .device_type = &a->device_type, .repeat = &a->repeat, .seed = &a->seed};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (!a->filter) return usage_error("probe", "missing option", "--filter");
    if (!a->points == !a->random)
        return usage_error("probe", "give exactly one of", "--points FILE, --random N");
    return RB_OK;
}

/* Loads what the probe needs: the filter (or exact), the volume, the points. */
static int prepare_probe(const probe_args *a, rb_filter *filter, int *exact, rb_volume *v,
                         double **xyz, size_t *count)
{
    int st = cli_reconstruction_inputs(a->filter, a->volume, filter, exact, v);
    if (st) return st;
    if (a->points) {
        if ((st = rb_csv_read_points(a->points, xyz, count))) return st;
    } else {
        *count = (size_t)a->random;
        if (!(*xyz = rb_probe_random_points(*count, a->seed))) {
            rb_error("out of memory for %zu points", *count);
            return RB_ERR_RUNTIME;
        }
    }
    double bits;
    if ((st = cli_check_device_type(*exact ? NULL : filter, a->filter, a->gradient,
                                    a->device_type)) ||
        (st = rb_volume_load(v)) || *exact)
        return st;
    return cli_store_samples(&a->storage, v, &bits);
}

int cmd_probe(int argc, char **argv)
{
    probe_args a;
    int st = parse_probe_args(argc, argv, &a), index, exact = 0;
    if (st) return st;
    rb_filter filter;
    rb_volume v = {0};
    rb_reconstruction r = {0};
    double *xyz = NULL;
    float *out = NULL;
    size_t count = 0;
    rb_cl cl = {0};
    rb_output o = {0};
    rb_cl_job j = {0}; /* released before the device is closed */
    if ((st = rb_cl_device_index(a.device, &index)) ||
        (st = prepare_probe(&a, &filter, &exact, &v, &xyz, &count)))
        goto done;
    if (!(out = malloc((count ? count : 1) * 4 * sizeof(float)))) {
        rb_error("out of memory for %zu results", count);
        st = RB_ERR_RUNTIME;
        goto done;
    }
    rb_probe_job job = {.recon = &r};
    rb_timing t;
    if ((st = rb_reconstruction_make(&r, &v, exact ? NULL : &filter, a.edge)) ||
        (st = rb_reconstruction_set_gradient(&r, a.gradient)) ||
        (st = cli_device_type(&r, &a.storage, a.device_type)) ||
        (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_probe_prepare(&cl, &job, xyz, count, &j)) ||
        (st = cli_run_job(&cl, &j, a.repeat, (double)count, &t)) ||
        (st = rb_probe_read(&cl, &job, &j, count, out)) || (st = rb_output_open(&o, a.output)))
        goto done;
    rb_probe_write(o.fp, xyz, count, out);
    st = rb_output_commit(&o);
    if (st == RB_OK && a.repeat) {
        char what[300];
        snprintf(what, sizeof what, "%s, %zu points", a.filter, count);
        cli_report_timing("probe", what, "point", &t, &cl, NULL);
    }
done:
    if (o.fp) rb_output_abort(&o);
    rb_cl_job_release(&j);
    rb_cl_close(&cl);
    rb_reconstruction_release(&r);
    rb_volume_free(&v);
    free(xyz);
    free(out);
    return st;
}
