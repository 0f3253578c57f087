#include "jobs/render.h"

#include "jobs/bounds.h"

#include "config.h"
#include "io/png.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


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
    const rb_volume *v = job->recon->volume;
    const rb_camera *c = &job->camera;
    view w;
    double radius2 = 0;
    for (int a = 0; a < 3; a++) {
        w.lo[a] = v->origin[a] - v->spacing[a] / 2;
        w.hi[a] = v->origin[a] + (v->n[a] - 0.5) * v->spacing[a];
        w.centre[a] = (w.lo[a] + w.hi[a]) / 2;
        radius2 += pow((w.hi[a] - w.lo[a]) / 2, 2);
    }
    double az = c->azimuth * RB_PI / 180, el = c->elevation * RB_PI / 180;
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

/* The bricks the kernel skips over: none (one brick, unbounded) for the exact signal or
 * with full_march. */
static int make_bricks(const rb_render_job *job, rb_bricks *b)
{
    const rb_reconstruction *r = job->recon;
    if (!r->exact && !job->full_march)
        return rb_bricks_build(&r->lattice, &r->kernel, r->edge, RB_BRICK_SIZE, b);
    *b = (rb_bricks){.size = 1 << 20, .count = {1, 1, 1}, .bound = malloc(4 * sizeof(float))};
    if (!b->bound) {
        rb_error("out of memory");
        return RB_ERR_RUNTIME;
    }
    b->bound[0] = -INFINITY, b->bound[1] = INFINITY, b->bound[2] = INFINITY, b->bound[3] = 0;
    return RB_OK;
}

/* The view and what the rays look for, as the kernel takes them. */
static rb_camera_arg camera_arg(const rb_render_job *job)
{
    view w = make_view(job);
    return (rb_camera_arg){f4(w.eye), f4(w.right), f4(w.up), f4(w.centre), f4(w.lo), f4(w.hi),
                           (float)w.pixel, job->camera.width, job->camera.height};
}

static rb_march_arg march_arg(const rb_render_job *job, const rb_bricks *bk)
{
    const rb_volume *v = &job->recon->lattice;
    double p[2], min_spacing = v->spacing[0];
    for (int a = 0; a < 3; a++)
        if (v->spacing[a] < min_spacing) min_spacing = v->spacing[a];
    rb_volume_signal(v, p);
    return (rb_march_arg){(float)job->iso, (float)(0.1 * min_spacing), (float)p[0], (float)p[1],
                          {{bk->count[0], bk->count[1], bk->count[2], 0}}, (float)bk->size};
}

/* The buffers (samples, words, bricks, pixels: j's first four) and the kernel's arguments. */
static int set_args(rb_cl *cl, const rb_render_job *job, const rb_bricks *bk, rb_cl_job *j)
{
    cl_mem *b = j->buffers;
    size_t pixels = (size_t)job->camera.width * job->camera.height;
    rb_lattice_arg lattice = rb_reconstruction_lattice(job->recon);
    rb_camera_arg camera = camera_arg(job);
    rb_march_arg ray = march_arg(job, bk);
    size_t bricks = (size_t)bk->count[0] * bk->count[1] * bk->count[2];
    int st;
    if ((st = rb_reconstruction_upload(cl, job->recon, 0, &b[0], &b[1])) ||
        (st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, 4 * sizeof(float) * bricks, bk->bound, &b[2])) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, pixels * sizeof(rb_pixel), NULL, &b[3])))
        return st;
    j->result = b[3];
    return rb_cl_args(j->kernels[0], RB_ARG(b[0]), RB_ARG(lattice), RB_ARG(b[1]), RB_ARG(camera),
                      RB_ARG(ray), RB_ARG(b[2]), RB_ARG(b[3]));
}

int rb_render_prepare(rb_cl *cl, const rb_render_job *job, rb_cl_job *j)
{
    const rb_reconstruction *r = job->recon;
    const rb_camera *c = &job->camera;
    /* tiles of 8x8 rays (ray bundles), fewer where the kernel allows less */
    const size_t items[2] = {(size_t)c->width, (size_t)c->height}, local[2] = {8, 8};
    int st;
    char options[512];
    rb_bricks bk = {0};
    memset(j, 0, sizeof *j);
    if (!r->exact) {
        rb_reconstruction_build_options(r, cl, 0, options, sizeof options);
    } else {
        snprintf(options, sizeof options, "-DRB_EXACT_SIGNAL=%d -cl-single-precision-constant",
                 rb_volume_signal(r->volume, (double[2]){0}));
    }
    if ((st = rb_cl_build(cl, "render.cl", options, &j->program)) ||
        (st = rb_cl_kernel(j->program, "render", &j->kernels[0])) ||
        (st = make_bricks(job, &bk)) || (st = set_args(cl, job, &bk, j)) ||
        (st = rb_cl_launch_sized(cl, j->kernels[0], 2, items, local, &j->launches[0])))
        rb_cl_job_release(j);
    else
        j->nlaunches = 1;
    rb_bricks_free(&bk);
    return st;
}

int rb_render_read(rb_cl *cl, const rb_render_job *job, const rb_cl_job *j, rb_pixel *pixels)
{
    size_t count = (size_t)job->camera.width * job->camera.height;
    int st = RB_OK;
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, j->result, CL_TRUE, 0, count * sizeof(rb_pixel),
                                    pixels, 0, NULL, NULL));
cleanup:
    return st;
}

int rb_render(rb_cl *cl, const rb_render_job *job, rb_pixel *pixels)
{
    rb_cl_job j;
    int st = rb_render_prepare(cl, job, &j);
    if (st) return st;
    if (!(st = rb_cl_job_run(cl, &j, NULL))) st = rb_render_read(cl, job, &j, pixels);
    rb_cl_job_release(&j);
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
    char filter[256], volume[4200], camera[128], iso[32];
    if (!grey) {
        rb_error("out of memory for a %dx%d image", c->width, c->height);
        return RB_ERR_RUNTIME;
    }
    rb_render_grey(pixels, count, grey);
    rb_reconstruction_name(job->recon, filter, sizeof filter);
    rb_volume_format(job->recon->volume, volume, sizeof volume);
    snprintf(camera, sizeof camera, "orthographic azimuth=%g elevation=%g zoom=%g size=%dx%d",
             c->azimuth, c->elevation, c->zoom, c->width, c->height);
    snprintf(iso, sizeof iso, "%.9g", job->iso);
    const rb_png_text texts[] = {{"filter", filter}, {"volume", volume}, {"camera", camera},
                                 {"iso", iso}, {"edge", job->recon->edge ? "clamp" : "zero"},
                                 {"Software", "reconbench " RB_VERSION},
                                 {"storage", job->storage}}; /* last: only when given */
    int st = rb_png_write(path, c->width, c->height, grey, texts,
                          (int)RB_COUNT(texts) - !job->storage);
    free(grey);
    return st;
}
