/* Isosurface rendering (paper §6.2, SPEC §6): camera, the render kernel, grey images. */
#ifndef RB_RENDER_H
#define RB_RENDER_H

#include "device/cl.h"
#include "catalogue/catalogue.h"
#include "kernels/reconstruct.h" /* edge modes */
#include "jobs/reconstruction.h"

typedef struct {
    double azimuth, elevation; /* degrees; z is up */
    double zoom;               /* 1 frames the volume's bounding sphere */
    int width, height;
} rb_camera;

/* Default view (SPEC §6): 512x512, azimuth 30, elevation 35, zoom 1. */
rb_camera rb_camera_default(void);

typedef struct {
    const rb_reconstruction *recon; /* or the exact signal of its volume */
    double iso;
    rb_camera camera;
    int full_march; /* 1: no empty-space skipping (to measure what it saves) */
    const char *storage; /* how the samples were stored, for the PNG's text; NULL: none */
} rb_render_job;

enum { RB_MISS = 0, RB_HIT_SURFACE = 1, RB_HIT_FACE = 2 };

/* Per pixel, as the kernel writes it. */
typedef struct {
    float grey;      /* 0..1 */
    float kind;      /* RB_MISS, RB_HIT_SURFACE, RB_HIT_FACE */
    float t;         /* along the ray from its origin */
    float normal[3]; /* outward, -grad f / |grad f| */
    float evaluations; /* reconstructions (values and the gradient) this ray took */
    float unused;
} rb_pixel;

/* Renders the job into pixels (width * height, row-major, top row first): prepared, run once
 * and read. */
int rb_render(rb_cl *cl, const rb_render_job *job, rb_pixel *pixels);

/* The job set up on the device, to run again and again (rb_cl_run_once over j's launches;
 * j's result holds the pixels). */
int rb_render_prepare(rb_cl *cl, const rb_render_job *job, rb_cl_job *j);

/* The pixels the last run of j (prepared for the job) left, as rb_render writes them. */
int rb_render_read(rb_cl *cl, const rb_render_job *job, const rb_cl_job *j, rb_pixel *pixels);

/* The ray of pixel (i, j): origin and unit direction (world), as the kernel builds it. */
void rb_render_ray(const rb_render_job *job, int i, int j, double origin[3], double dir[3]);

/* 8-bit grey of the pixels (background 0). */
void rb_render_grey(const rb_pixel *pixels, size_t count, unsigned char *grey);

/* Writes pixels as PNG with tEXt chunks: filter, volume, camera, iso, edge, software, and
 * storage when the job names one. */
int rb_render_write_png(const char *path, const rb_render_job *job, const rb_pixel *pixels);

#endif
