/* The kernels' arguments that are more than a buffer or a number, as structs the host fills
 * and the kernels read, declared once for both dialects (cl_float4 and float4 share size and
 * 16-byte alignment). */
#ifndef RB_ARGS_H
#define RB_ARGS_H

#ifdef __OPENCL_C_VERSION__
typedef float4 rb_float4;
typedef int4 rb_int4;
#else
#include <CL/cl.h>
typedef cl_float4 rb_float4;
typedef cl_int4 rb_int4;
#endif

/* A lattice of samples: its size and its place in the world. */
typedef struct {
    rb_int4 n;             /* samples along x, y, z (x fastest in memory) */
    rb_float4 origin;      /* world position of sample (0, 0, 0) */
    rb_float4 inv_spacing; /* world x -> lattice position (x - origin) * inv_spacing */
    int edge;              /* RB_EDGE_ZERO or RB_EDGE_CLAMP */
    int gradient;          /* RB_GRADIENT_EXACT, _CENTRAL or _LATTICE (reconstruct.h) */
} rb_lattice_arg;

/* An orthographic view of the lattice box: the ray of pixel (i, j) starts outside the box
 * along eye (towards the viewer) and travels -eye. */
typedef struct {
    rb_float4 eye, right, up, centre;
    rb_float4 box_lo, box_hi; /* the lattice box, samples covering their cells */
    float pixel;              /* world size of a pixel */
    int width, height;
} rb_camera_arg;

/* What the ray looks for and how it steps. */
typedef struct {
    float iso;        /* the isovalue */
    float march;      /* the march step, world units (0.1 sample spacing) */
    float p0, p1;     /* the analytic signal's parameters (RB_EXACT_SIGNAL) */
    rb_int4 bricks;   /* bricks of the empty-space bounds along x, y, z */
    float brick_size; /* samples per brick side */
} rb_march_arg;

#endif
