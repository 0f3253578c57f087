/* reconbench render (SPEC §6, §9): isosurface images, and the paper's figures. */
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "jobs/render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char usage_render[] =
    "usage: reconbench render --filter SPEC [--volume SPEC] -o FILE.png [options]\n"
    "       reconbench render --paper-figures -o DIR [options]\n"
    "\n"
    "Ray-casts the isosurface f = iso of the reconstruction (or, with --filter exact, of the\n"
    "analytic signal): march at 0.1 sample spacing, longer where per-brick bounds prove f\n"
    "stays below iso, bisection to 1e-4 spacing, shading with the exact gradient (Lambert +\n"
    "Blinn-Phong, light beside the eye). 8-bit grey PNG with tEXt chunks.\n"
    "\n"
    "  --filter SPEC      a filter of `reconbench list`, or exact\n"
    "  --volume SPEC      ml (default), cube[:...], raw:path=F,n=NX,NY,NZ,type=T or\n"
    "                     nrrd:path=F (these two need --iso)\n"
    "  --iso V            isovalue (default: the volume's, 0.5 for ml and cube)\n"
    "  --size WxH         image size (default 512x512)\n"
    "  --azimuth DEG      view azimuth about z (default 30)\n"
    "  --elevation DEG    view elevation, -89 to 89 (default 35)\n"
    "  --zoom Z           1 frames the volume's bounding sphere (default 1)\n"
    "  --edge MODE        zero (default) or clamp\n"
    "  --storage KIND     the samples as stored (as for probe)\n"
    "  --device-type T    f32 (default) or stored (as for probe)\n"
    "  --gradient MODE    the shading normal's gradient: exact (default), central or lattice\n"
    "                     (as for probe)\n"
    "  --repeat R         time R renders after a warm-up; report on stderr\n"
    "  --full-march       march every step (no empty-space skipping; to measure what it saves)\n"
    "  --paper-figures    write Figures 5, 8 and 9 of the paper into the folder given by -o\n"
    "  -o PATH            the PNG (or the folder, with --paper-figures)\n"
    "  --device N, --kernels DIR   as for probe\n";

typedef struct {
    const char *filter, *volume, *output, *device, *kernels, *iso;
    int edge, gradient, device_type;
    rb_storage storage;
    rb_camera camera;
    long repeat;
    int figures, full_march;
} render_args;

/* render's own options: the isovalue, the view, the figures, the march. */
static int take_render_option(int c, const char *arg, void *args)
{
    render_args *a = args;
    switch (c) {
    case 'i': a->iso = arg; return RB_OK;
    case 'P': a->figures = 1; return RB_OK;
    case 'F': a->full_march = 1; return RB_OK;
    case 'a': return parse_real(arg, "--azimuth", -3600, 3600, &a->camera.azimuth);
    case 'e': return parse_real(arg, "--elevation", -89, 89, &a->camera.elevation);
    case 'z': return parse_real(arg, "--zoom", 1e-3, 1e3, &a->camera.zoom);
    }
    return RB_OK;
}

static int parse_render_args(int argc, char **argv, render_args *a)
{
    static const struct option own[] = {
        {"iso", required_argument, 0, 'i'},       {"azimuth", required_argument, 0, 'a'},
        {"elevation", required_argument, 0, 'e'}, {"zoom", required_argument, 0, 'z'},
        {"paper-figures", no_argument, 0, 'P'},   {"full-march", no_argument, 0, 'F'},
        {0, 0, 0, 0}};
    static const cli_command command = {"render", usage_render, own, take_render_option};
    *a = (render_args){.volume = "ml", .edge = RB_EDGE_ZERO, .camera = rb_camera_default()};
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .filter = &a->filter, .volume = &a->volume, .edge = &a->edge,
                               .gradient = &a->gradient, .storage = &a->storage,
                               .device_type = &a->device_type,
                               .repeat = &a->repeat, .image = &a->camera};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (!a->output) return usage_error("render", "missing option", "-o");
    if (!a->figures && !a->filter) return usage_error("render", "missing option", "--filter");
    if (a->figures && a->filter)
        return usage_error("render", "--paper-figures chooses its own filters; drop", "--filter");
    return RB_OK;
}

/* Parses filter and volume, loads the volume, fixes the isovalue. */
static int prepare_render(const char *filter_spec, const char *volume_spec, const char *iso,
                          rb_filter *filter, int *exact, rb_volume *v, double *iso_value)
{
    int st = cli_reconstruction_inputs(filter_spec, volume_spec, filter, exact, v);
    if (st) return st;
    *iso_value = v->iso;
    if (iso && parse_real(iso, "--iso", -1e30, 1e30, iso_value)) return RB_ERR_INPUT;
    if (isnan(*iso_value)) {
        rb_error("a raw volume has no default isovalue: give --iso V (in the file's units)");
        return RB_ERR_INPUT;
    }
    return rb_volume_load(v);
}

/* The --repeat line of a render: its rays, and the mean reconstructions a ray took. */
static void report_render_timing(const rb_cl *cl, const char *filter, const rb_camera *c,
                                 const rb_pixel *pixels, const rb_timing *t)
{
    size_t count = (size_t)c->width * c->height;
    double evaluations = 0;
    for (size_t i = 0; i < count; i++) evaluations += pixels[i].evaluations;
    char what[300], note[64];
    snprintf(what, sizeof what, "%s, %dx%d rays", filter, c->width, c->height);
    snprintf(note, sizeof note, "; %.1f reconstructions a ray", evaluations / (double)count);
    cli_report_timing("render", what, "ray", t, cl, note);
}

/* One image: filter on volume into path. */
static int render_one(rb_cl *cl, const char *filter_spec, const char *volume_spec,
                      const render_args *a, const char *path)
{
    rb_filter filter;
    rb_volume v = {0};
    rb_reconstruction r = {0};
    int exact, st;
    double iso, bits;
    rb_pixel *pixels = NULL;
    rb_cl_job j = {0}; /* released before the device is closed */
    if ((st = prepare_render(filter_spec, volume_spec, a->iso, &filter, &exact, &v, &iso)) ||
        (st = cli_check_device_type(exact ? NULL : &filter, filter_spec, a->gradient,
                                    a->device_type)) ||
        (!exact && (st = cli_store_samples(&a->storage, &v, &bits))) ||
        (st = rb_reconstruction_make(&r, &v, exact ? NULL : &filter, a->edge)) ||
        (st = rb_reconstruction_set_gradient(&r, a->gradient)) ||
        (st = cli_device_type(&r, &a->storage, a->device_type)))
        goto done;
    char stored[64];
    rb_storage_format(&a->storage, stored, sizeof stored);
    rb_render_job job = {&r, iso, a->camera, a->full_march,
                         a->storage.kind == RB_STORE_F32 ? NULL : stored};
    size_t count = (size_t)a->camera.width * a->camera.height;
    if (!(pixels = malloc(count * sizeof *pixels))) {
        rb_error("out of memory for a %dx%d image", a->camera.width, a->camera.height);
        st = RB_ERR_RUNTIME;
        goto done;
    }
    rb_timing t;
    if ((st = rb_render_prepare(cl, &job, &j)) ||
        (st = cli_run_job(cl, &j, a->repeat, (double)count, &t)) ||
        (st = rb_render_read(cl, &job, &j, pixels)) ||
        (st = rb_render_write_png(path, &job, pixels)))
        goto done;
    if (a->repeat) report_render_timing(cl, filter_spec, &a->camera, pixels, &t);
done:
    rb_cl_job_release(&j);
    rb_reconstruction_release(&r);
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
    double t0 = rb_seconds();
    int n = (int)RB_COUNT(paper_figures);
    for (int i = 0; i < n; i++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", a->output, paper_figures[i].file);
        fprintf(stderr, "render %d/%d: %s (%s on %s), %.1f s elapsed\n", i + 1, n,
                paper_figures[i].file, paper_figures[i].filter, paper_figures[i].volume,
                rb_seconds() - t0);
        render_args fig = *a;
        fig.camera.zoom *= paper_figures[i].zoom;
        int st = render_one(cl, paper_figures[i].filter, paper_figures[i].volume, &fig, path);
        if (st) return st;
    }
    fprintf(stderr, "render: %d figures in %.1f s\n", n, rb_seconds() - t0);
    return RB_OK;
}

int cmd_render(int argc, char **argv)
{
    render_args a;
    int st = parse_render_args(argc, argv, &a), index;
    if (st) return st;
    rb_cl cl = {0};
    if ((st = rb_cl_device_index(a.device, &index))) return st;
    if (!a.figures) {
        /* check the inputs before the device is opened */
        rb_filter f;
        rb_volume v;
        int exact;
        if ((st = cli_reconstruction_inputs(a.filter, a.volume, &f, &exact, &v))) return st;
    }
    if ((st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a.kernels)))) return st;
    st = a.figures ? render_figures(&cl, &a) : render_one(&cl, a.filter, a.volume, &a, a.output);
    rb_cl_close(&cl);
    return st;
}
