/* reconbench resample (SPEC §12): the volume on a new parallel lattice, as NRRD. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "kernels/reconstruct.h"
#include "jobs/resample.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_resample[] =
    "usage: reconbench resample --filter SPEC [--volume SPEC] [--scale S|SX,SY,SZ]\n"
    "                           [--offset O|OX,OY,OZ] [--size NX,NY,NZ] [--edge zero|clamp]\n"
    "                           [--method separable|brute-force] [--check] [--repeat R]\n"
    "                           -o FILE.nrrd [--device N] [--kernels DIR]\n"
    "\n"
    "Reconstructs the volume on a new lattice parallel to its own: output sample j of an axis\n"
    "lies at input lattice position OFFSET + j / SCALE. Writes raw floats with an NRRD header\n"
    "(sizes, spacings, axis mins in world units; Teem's unu and ParaView read it).\n"
    "\n"
    "  --scale S        output samples per input sample, one or per axis (default 1)\n"
    "  --offset O       input lattice position of output sample 0 (default 0)\n"
    "  --size N,N,N     output samples per axis (default: to the input lattice's end,\n"
    "                   floor((n - 1 - O) S) + 1)\n"
    "  --method M       separable (default): three passes, one axis at a time, O(r) work per\n"
    "                   output sample (separable filters); brute-force: the 3D filter at\n"
    "                   every output point, O(r^3) (any filter)\n"
    "  --check          also run the other method; fail unless within 1e-6 everywhere\n"
    "  --repeat R       time R runs after a warm-up; report on stderr\n";

typedef struct {
    const char *filter, *volume, *output, *device, *kernels;
    int edge, method, check;
    long repeat;
    double scale[3], offset[3];
    int size[3];
} resample_args;

/* "V" (all three axes) or "VX,VY,VZ", each in [lo, hi]. */
static int parse_triple(const char *text, const char *flag, double lo, double hi, double out[3])
{
    char buf[256], *parts[3] = {buf, NULL, NULL};
    if (strlen(text) >= sizeof buf) return usage_error("resample", "bad value", text);
    strcpy(buf, text);
    int n = 1;
    for (char *c = buf; *c && n <= 3; c++)
        if (*c == ',') {
            *c = '\0';
            if (n < 3) parts[n] = c + 1;
            n++;
        }
    if (n != 1 && n != 3) {
        rb_error("%s '%s': give one value or three, comma-separated", flag, text);
        return RB_ERR_INPUT;
    }
    for (int a = 0; a < 3; a++)
        if (parse_real(parts[n == 1 ? 0 : a], flag, lo, hi, &out[a])) return RB_ERR_INPUT;
    return RB_OK;
}

/* --size N,N,N: whole numbers of output samples. */
static int parse_whole_size(const char *text, int size[3])
{
    double whole[3];
    if (parse_triple(text, "--size", 1, 4096, whole)) return RB_ERR_INPUT;
    for (int i = 0; i < 3; i++) {
        if (whole[i] != floor(whole[i])) return usage_error("resample", "--size must be whole numbers, not", text);
        size[i] = (int)whole[i];
    }
    return RB_OK;
}

/* resample's own options: the filter (the last given counts), the new lattice, the method. */
static int take_resample_option(int c, const char *arg, void *args)
{
    resample_args *a = args;
    switch (c) {
    case 'f': a->filter = arg; return RB_OK;
    case 's': return parse_triple(arg, "--scale", 1e-3, 64, a->scale);
    case 'O': return parse_triple(arg, "--offset", -1e4, 1e4, a->offset);
    case 'z': return parse_whole_size(arg, a->size);
    case 'c': a->check = 1; return RB_OK;
    case 'm':
        if (strcmp(arg, "separable") == 0) a->method = RB_RESAMPLE_SEPARABLE;
        else if (strcmp(arg, "brute-force") == 0) a->method = RB_RESAMPLE_BRUTE_FORCE;
        else return usage_error("resample", "unknown --method (separable, brute-force)", arg);
        return RB_OK;
    }
    return RB_OK;
}

static int parse_resample_args(int argc, char **argv, resample_args *a)
{
    static const struct option own[] = {
        {"filter", required_argument, 0, 'f'}, {"scale", required_argument, 0, 's'},
        {"offset", required_argument, 0, 'O'}, {"size", required_argument, 0, 'z'},
        {"method", required_argument, 0, 'm'}, {"check", no_argument, 0, 'c'},
        {0, 0, 0, 0}};
    static const cli_command command = {"resample", usage_resample, own, take_resample_option};
    *a = (resample_args){.volume = "ml", .edge = RB_EDGE_ZERO, .scale = {1, 1, 1}};
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .volume = &a->volume, .edge = &a->edge, .repeat = &a->repeat};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (!a->filter) return usage_error("resample", "missing option", "--filter");
    if (!a->output) return usage_error("resample", "missing option", "-o");
    return RB_OK;
}

/* The largest difference between the two methods' outputs. */
static int check_methods(rb_cl *cl, const rb_resample_job *job, int method, const float *out,
                         size_t count)
{
    float *other = malloc(count * sizeof *other);
    if (!other) {
        rb_error("out of memory for --check");
        return RB_ERR_RUNTIME;
    }
    int st = rb_resample(cl, job, !method, other);
    double worst = 0;
    for (size_t i = 0; st == RB_OK && i < count; i++) worst = fmax(worst, fabs((double)out[i] - other[i]));
    free(other);
    if (st) return st;
    fprintf(stderr, "resample: separable and brute force differ by at most %.3g\n", worst);
    if (worst > 1e-6) {
        rb_error("--check: the two methods differ by %.3g (allowed 1e-6)", worst);
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

int cmd_resample(int argc, char **argv)
{
    resample_args a;
    int st = parse_resample_args(argc, argv, &a), index, m[3];
    if (st) return st;
    rb_filter f;
    rb_volume v = {0};
    rb_reconstruction r = {0};
    rb_cl cl = {0};
    float *out = NULL;
    rb_cl_job j = {0}; /* released before the device is closed */
    rb_timing t;
    if ((st = rb_cl_device_index(a.device, &index)) || (st = rb_filter_parse(a.filter, &f)) ||
        (st = rb_volume_parse(a.volume, &v)))
        goto done;
    rb_resample_job job = {&r, {a.scale[0], a.scale[1], a.scale[2]},
                           {a.offset[0], a.offset[1], a.offset[2]}, {a.size[0], a.size[1], a.size[2]}};
    rb_resample_size(&job, v.n, m);
    size_t count = (size_t)m[0] * m[1] * m[2];
    if (count > (size_t)1 << 30) {
        rb_error("output of %d x %d x %d samples is too large (at most 2^30)", m[0], m[1], m[2]);
        st = RB_ERR_INPUT;
        goto done;
    }
    if (!(out = malloc(count * sizeof *out))) {
        rb_error("out of memory for %zu output samples", count);
        st = RB_ERR_RUNTIME;
        goto done;
    }
    if ((st = rb_volume_load(&v)) || (st = rb_reconstruction_make(&r, &v, &f, a.edge)) ||
        (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels))) ||
        (st = rb_resample_prepare(&cl, &job, a.method, &j)) ||
        (st = cli_run_job(&cl, &j, a.repeat, (double)count, &t)) ||
        (st = rb_resample_read(&cl, &job, &j, out)))
        goto done;
    rb_cl_job_release(&j); /* before --check sets up the other method */
    if ((a.check && (st = check_methods(&cl, &job, a.method, out, count))) ||
        (st = rb_resample_write_nrrd(a.output, &job, out)))
        goto done;
    if (a.repeat) {
        char what[300];
        snprintf(what, sizeof what, "%s, %s, %dx%dx%d output samples", a.filter,
                 a.method ? "brute force" : "separable", m[0], m[1], m[2]);
        cli_report_timing("resample", what, "sample", &t, &cl, NULL);
    }
done:
    rb_cl_job_release(&j);
    free(out);
    rb_cl_close(&cl);
    rb_reconstruction_release(&r);
    rb_volume_free(&v);
    return st;
}
