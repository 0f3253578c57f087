#include "render.h"

#include "bounds.h"
#include "prefilter.h"

#include "config.h"
#include "rb_png.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

rb_camera rb_camera_default(void) { return (rb_camera){30, 35, 1, 512, 512}; }

typedef struct {
    double eye[3], right[3], up[3], centre[3], pixel, lo[3], hi[3];
} view;

static void normalize3(double *v)
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; a++) v[a] /= n;
}

/* The lattice box (samples cover their cells) and an orthographic view of its bounding
 * sphere: eye towards the viewer, right = -eye x z, up = right x -eye. */
static view make_view(const rb_render_job *job)
{
    const rb_volume *v = job->volume;
    const rb_camera *c = &job->camera;
    view w;
    double radius2 = 0;
    for (int a = 0; a < 3; a++) {
        w.lo[a] = v->origin[a] - v->spacing[a] / 2;
        w.hi[a] = v->origin[a] + (v->n[a] - 0.5) * v->spacing[a];
        w.centre[a] = (w.lo[a] + w.hi[a]) / 2;
        radius2 += pow((w.hi[a] - w.lo[a]) / 2, 2);
    }
    double az = c->azimuth * PI / 180, el = c->elevation * PI / 180;
    w.eye[0] = cos(el) * cos(az), w.eye[1] = cos(el) * sin(az), w.eye[2] = sin(el);
    w.right[0] = -w.eye[1], w.right[1] = w.eye[0], w.right[2] = 0; /* -eye x z */
    normalize3(w.right);
    w.up[0] = -(w.right[1] * w.eye[2] - w.right[2] * w.eye[1]); /* right x -eye */
    w.up[1] = -(w.right[2] * w.eye[0] - w.right[0] * w.eye[2]);
    w.up[2] = -(w.right[0] * w.eye[1] - w.right[1] * w.eye[0]);
    w.pixel = 2 * sqrt(radius2) / (c->zoom * (c->width < c->height ? c->width : c->height));
    return w;
}

void rb_render_ray(const rb_render_job *job, int i, int j, double origin[3], double dir[3])
{
    view w = make_view(job);
    const rb_camera *c = &job->camera;
    double reach = 0;
    for (int a = 0; a < 3; a++) reach += pow(w.hi[a] - w.lo[a], 2);
    reach = sqrt(reach);
    double du = (i + 0.5 - c->width * 0.5) * w.pixel, dv = (c->height * 0.5 - (j + 0.5)) * w.pixel;
    for (int a = 0; a < 3; a++) {
        origin[a] = w.centre[a] + du * w.right[a] + dv * w.up[a] + reach * w.eye[a];
        dir[a] = -w.eye[a];
    }
}

static cl_float4 f4(const double *v)
{
    cl_float4 r = {{(float)v[0], (float)v[1], (float)v[2], 0}};
    return r;
}

typedef struct {
    cl_mem samples, words, bricks, out;
} render_buffers;

/* The bricks the kernel skips over: none (one brick, unbounded) for the exact signal or
 * with full_march. */
static int make_bricks(const rb_render_job *job, rb_bricks *b)
{
    if (job->filter && !job->full_march)
        return rb_bricks_build(job->volume, job->filter, job->edge, RB_BRICK_SIZE, b);
    *b = (rb_bricks){.size = 1 << 20, .count = {1, 1, 1}, .bound = malloc(4 * sizeof(float))};
    if (!b->bound) {
        rb_error("out of memory");
        return RB_ERR_RUNTIME;
    }
    b->bound[0] = -INFINITY, b->bound[1] = INFINITY, b->bound[2] = INFINITY, b->bound[3] = 0;
    return RB_OK;
}

static int set_args(rb_cl *cl, cl_kernel k, const rb_render_job *job, const rb_bricks *bk,
                    render_buffers *b)
{
    const rb_volume *v = job->volume;
    view w = make_view(job);
    double inv[3], min_spacing = v->spacing[0];
    for (int a = 0; a < 3; a++) {
        inv[a] = 1 / v->spacing[a];
        if (v->spacing[a] < min_spacing) min_spacing = v->spacing[a];
    }
    double p[2];
    rb_volume_signal(v, p);
    float p0 = (float)p[0], p1 = (float)p[1];
    float pixel = (float)w.pixel, iso = (float)job->iso, march = (float)(0.1 * min_spacing);
    float brick_size = (float)bk->size;
    cl_float4 origin = f4(v->origin), inv_spacing = f4(inv), lo = f4(w.lo), hi = f4(w.hi);
    cl_float4 eye = f4(w.eye), right = f4(w.right), up = f4(w.up), centre = f4(w.centre);
    size_t pixels = (size_t)job->camera.width * job->camera.height;
    if (rb_cl_buffer(cl, CL_MEM_READ_ONLY, rb_volume_count(v) * sizeof(float), v->samples,
                     &b->samples) ||
        (job->filter ? rb_cl_filter_buffer(cl, job->filter, 0, &b->words)
                     : rb_cl_real_buffer(cl, 0, (double[RB_FILTER_WORDS]){0}, RB_FILTER_WORDS,
                                         &b->words)) ||
        rb_cl_buffer(cl, CL_MEM_READ_ONLY,
                     4 * sizeof(float) * bk->count[0] * bk->count[1] * bk->count[2], bk->bound,
                     &b->bricks) ||
        rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, pixels * sizeof(rb_pixel), NULL, &b->out))
        return RB_ERR_RUNTIME;
    const struct {
        size_t size;
        const void *value;
    } args[] = {{sizeof(cl_mem), &b->samples}, {sizeof(int), &v->n[0]}, {sizeof(int), &v->n[1]},
                {sizeof(int), &v->n[2]}, {sizeof(int), &job->edge}, {sizeof(cl_mem), &b->words},
                {sizeof origin, &origin}, {sizeof inv_spacing, &inv_spacing}, {sizeof p0, &p0},
                {sizeof p1, &p1}, {sizeof lo, &lo}, {sizeof hi, &hi}, {sizeof eye, &eye},
                {sizeof right, &right}, {sizeof up, &up}, {sizeof centre, &centre},
                {sizeof pixel, &pixel}, {sizeof(int), &job->camera.width},
                {sizeof(int), &job->camera.height}, {sizeof iso, &iso}, {sizeof march, &march},
                {sizeof(cl_mem), &b->bricks}, {sizeof(int), &bk->count[0]},
                {sizeof(int), &bk->count[1]}, {sizeof(int), &bk->count[2]},
                {sizeof brick_size, &brick_size}, {sizeof(cl_mem), &b->out}};
    for (cl_uint i = 0; i < RB_COUNT(args); i++)
        if (rb_cl_arg(k, i, args[i].size, args[i].value)) return RB_ERR_RUNTIME;
    return RB_OK;
}

/* Tiles of 8x8 rays (ray bundles), fewer where the kernel allows less. */
static int enqueue(rb_cl *cl, cl_kernel k, const rb_camera *c, rb_runs *runs, double *ms)
{
    size_t limit = 0, local[2] = {8, 8};
    if (rb_cl_group_limit(cl, k, &limit)) return RB_ERR_RUNTIME;
    while (local[0] * local[1] > limit) local[local[0] >= local[1] ? 0 : 1] /= 2;
    size_t global[2] = {(c->width + local[0] - 1) / local[0] * local[0],
                        (c->height + local[1] - 1) / local[1] * local[1]};
    return rb_cl_run_timed(cl, k, 2, global, local, runs, ms);
}

static int render(rb_cl *cl, const rb_render_job *job, rb_pixel *pixels, rb_runs *runs, double *ms)
{
    int st;
    char options[256];
    cl_program program = NULL;
    cl_kernel k = NULL;
    render_buffers b = {0};
    rb_bricks bk = {0};
    size_t count = (size_t)job->camera.width * job->camera.height;
    if (job->filter) {
        rb_filter_build_options(job->filter, 0, options, sizeof options);
    } else {
        snprintf(options, sizeof options, "-DRB_EXACT_SIGNAL=%d -cl-single-precision-constant",
                 rb_volume_signal(job->volume, (double[2]){0}));
    }
    if ((st = rb_cl_build(cl, "render.cl", options, &program)) ||
        (st = rb_cl_kernel(program, "render", &k)) || (st = make_bricks(job, &bk)) ||
        (st = set_args(cl, k, job, &bk, &b)) ||
        (st = enqueue(cl, k, &job->camera, runs, ms)))
        goto cleanup;
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, b.out, CL_TRUE, 0, count * sizeof(rb_pixel), pixels,
                                    0, NULL, NULL));
cleanup:
    rb_bricks_free(&bk);
    if (b.out) clReleaseMemObject(b.out);
    if (b.bricks) clReleaseMemObject(b.bricks);
    if (b.words) clReleaseMemObject(b.words);
    if (b.samples) clReleaseMemObject(b.samples);
    if (k) clReleaseKernel(k);
    if (program) clReleaseProgram(program);
    return st;
}

/* The job as the kernels run it: a prefiltered family's filter and coefficients. */
int rb_render(rb_cl *cl, const rb_render_job *job, rb_pixel *pixels, rb_runs *runs, double *ms)
{
    rb_reconstruction r;
    rb_render_job as = *job;
    if (!job->filter) return render(cl, job, pixels, runs, ms);
    int st = rb_reconstruction_make(job->filter, job->volume, &r);
    if (st) return st;
    as.filter = &r.filter, as.volume = &r.volume;
    st = render(cl, &as, pixels, runs, ms);
    rb_reconstruction_release(&r);
    return st;
}

void rb_render_grey(const rb_pixel *pixels, size_t count, unsigned char *grey)
{
    for (size_t i = 0; i < count; i++)
        grey[i] = pixels[i].kind == RB_MISS ? 0 : (unsigned char)lrint(255 * pixels[i].grey);
}

int rb_render_write_png(const char *path, const rb_render_job *job, const rb_pixel *pixels)
{
    const rb_camera *c = &job->camera;
    size_t count = (size_t)c->width * c->height;
    unsigned char *grey = malloc(count);
    char filter[256] = "exact", volume[4200], camera[128], iso[32];
    if (!grey) {
        rb_error("out of memory for a %dx%d image", c->width, c->height);
        return RB_ERR_RUNTIME;
    }
    rb_render_grey(pixels, count, grey);
    if (job->filter) rb_filter_format(job->filter, filter, sizeof filter);
    rb_volume_format(job->volume, volume, sizeof volume);
    snprintf(camera, sizeof camera, "orthographic azimuth=%g elevation=%g zoom=%g size=%dx%d",
             c->azimuth, c->elevation, c->zoom, c->width, c->height);
    snprintf(iso, sizeof iso, "%.9g", job->iso);
    const rb_png_text texts[] = {{"filter", filter}, {"volume", volume}, {"camera", camera},
                                 {"iso", iso}, {"edge", job->edge ? "clamp" : "zero"},
                                 {"Software", "reconbench " RB_VERSION}};
    int st = rb_png_write(path, c->width, c->height, grey, texts, (int)RB_COUNT(texts));
    free(grey);
    return st;
}
