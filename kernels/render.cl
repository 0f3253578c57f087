/* Isosurface ray caster (paper §6.2, SPEC §6): one work-item per ray, work-groups are tiles of
 * neighbouring rays. Orthographic camera; march inside the lattice box 0.1 sample spacing a
 * step, longer only where per-brick bounds prove that f stays below iso (skipping whole
 * bricks, or a step the brick's slope bound allows), bisect the first sign change of
 * f - iso, shade with the exact gradient.
 * Built with the filter's options (rb_filter_build_options) or -DRB_EXACT_SIGNAL=kind (the
 * analytic signal). */
#include "args.h"
#include "reconstruct.h"
#include "signals.h"

typedef struct {
    rb_lattice_arg lattice; /* the samples go beside it: an image (weights=texture) cannot be in a struct */
    rb_filter filter;
    float p0, p1; /* analytic signal parameters */
} field;

/* f at world point x; its world gradient into grad unless grad is null. */
inline real field_value(const field *fd, RB_SAMPLES samples, float4 x, real *grad)
{
#ifdef RB_EXACT_SIGNAL
    (void)samples;
    real g[3];
    real v = rb_signal_value(RB_EXACT_SIGNAL, fd->p0, fd->p1, x.x, x.y, x.z, g);
    if (grad) { grad[0] = g[0]; grad[1] = g[1]; grad[2] = g[2]; }
    return v;
#else
    const rb_lattice_arg *l = &fd->lattice;
    float4 u = (x - l->origin) * l->inv_spacing;
    real v = RB_RECONSTRUCT_AT(&fd->filter, samples, l, u.x, u.y, u.z, grad);
    if (grad) {
        grad[0] *= l->inv_spacing.x;
        grad[1] *= l->inv_spacing.y;
        grad[2] *= l->inv_spacing.z;
    }
    return v;
#endif
}

/* Slab test of the ray o + t d against the box [lo, hi]: entry and exit t, entry face axis. */
inline int box_hit(float4 o, float4 d, float4 lo, float4 hi, float *t0, float *t1, int *face)
{
    float tin = -INFINITY, tout = INFINITY;
    float oa[3] = {o.x, o.y, o.z}, da[3] = {d.x, d.y, d.z};
    float la[3] = {lo.x, lo.y, lo.z}, ha[3] = {hi.x, hi.y, hi.z};
    *face = 0;
    for (int a = 0; a < 3; a++) {
        if (fabs(da[a]) < 1e-12f) {
            if (oa[a] < la[a] || oa[a] > ha[a]) return 0;
            continue;
        }
        float ta = (la[a] - oa[a]) / da[a], tb = (ha[a] - oa[a]) / da[a];
        float near = fmin(ta, tb), far = fmax(ta, tb);
        if (near > tin) { tin = near; *face = a; }
        tout = fmin(tout, far);
    }
    *t0 = tin;
    *t1 = tout;
    return tin < tout;
}

/* Per-brick bounds of the reconstruction (src/jobs/bounds.c): bricks of `size` samples tiling
 * lattice positions u + 1/2 in [0, n]; each brick's (lower, upper, slope bound, 0), the
 * slope bound in lattice units along any direction. */
typedef struct {
    __global const float4 *bound;
    int4 n;
    float size;
} bricks;

/* The bounds of the brick holding the ray's point at s (u0 + s du in lattice units), and
 * in *exit the parameter where the ray leaves that brick. */
inline float4 brick_at(const bricks *bk, float4 u0, float4 du, float s, float *exit)
{
    float4 u = u0 + s * du;
    float ua[3] = {u.x, u.y, u.z}, oa[3] = {u0.x, u0.y, u0.z}, da[3] = {du.x, du.y, du.z};
    int n[3] = {bk->n.x, bk->n.y, bk->n.z}, b[3];
    *exit = INFINITY;
    for (int a = 0; a < 3; a++) {
        b[a] = clamp((int)floor((ua[a] + 0.5f) / bk->size), 0, n[a] - 1);
        if (da[a] == 0) continue;
        float face = (b[a] + (da[a] > 0 ? 1 : 0)) * bk->size - 0.5f;
        *exit = fmin(*exit, (face - oa[a]) / da[a]);
    }
    return bk->bound[(b[2] * bk->n.y + b[1]) * bk->n.x + b[0]];
}

/* The bisection ends when the bracket is below this many sample spacings (SPEC §6), or
 * after RB_MAX_BISECTIONS halvings, where floats stop halving. */
#define RB_BRACKET 1e-4f
#define RB_MAX_BISECTIONS 30

/* out per pixel: grey (0..1), kind (0 miss, 1 isosurface, 2 entry face already inside),
 * t (distance from the ray origin), outward normal -grad f/|grad f| x, y, z, the number of
 * reconstructions the ray took, 0. */
__kernel void render(RB_SAMPLES samples, const rb_lattice_arg lattice,
                     RB_CONSTANT const real *filter_words, const rb_camera_arg camera,
                     const rb_march_arg ray, __global const float4 *brick_bound,
                     __global float *out)
{
    int i = get_global_id(0), j = get_global_id(1);
    int width = camera.width, height = camera.height;
    if (i >= width || j >= height) return;
    field fd;
    fd.lattice = lattice;
#ifndef RB_EXACT_SIGNAL
    fd.filter = rb_filter_from_words(filter_words);
#else
    (void)filter_words; /* the analytic signal has no filter */
#endif
    fd.p0 = ray.p0;
    fd.p1 = ray.p1;
    float4 eye = camera.eye, right = camera.right, up = camera.up, centre = camera.centre;
    float4 box_lo = camera.box_lo, box_hi = camera.box_hi;
    float4 origin = lattice.origin, inv_spacing = lattice.inv_spacing;
    float pixel = camera.pixel, iso = ray.iso, march = ray.march;

    float reach = fast_length(box_hi - box_lo);
    float4 d = -eye;
    float4 o = centre + ((i + 0.5f) - width * 0.5f) * pixel * right +
               (height * 0.5f - (j + 0.5f)) * pixel * up + reach * eye;
    __global float *px = out + 8 * ((size_t)j * width + i);
    for (int k = 0; k < 8; k++) px[k] = 0;

    float t0, t1;
    int face;
    if (!box_hit(o, d, box_lo, box_hi, &t0, &t1, &face)) return;
    /* march from the entry point p, in s = t - t0: keeps the float steps fine */
    float4 n = (float4)(0), p = o + t0 * d;
    float t = t0, span = t1 - t0;
    int kind = 0;
    int evals = 1; /* reconstructions of this ray, the cost the bricks save */
    float fa = field_value(&fd, samples, p, 0);
    if (fa - iso >= 0) {
        /* the ray enters where the volume is already inside: show the cut face */
        kind = 2;
        float axis[3] = {0, 0, 0};
        axis[face] = -sign((face == 0 ? d.x : face == 1 ? d.y : d.z));
        n = (float4)(axis[0], axis[1], axis[2], 0);
    } else {
        bricks bk = {brick_bound, ray.bricks, ray.brick_size};
        float4 u0 = (p - origin) * inv_spacing, du = d * inv_spacing;
        float per_s = length(du); /* sample spacings per unit of s */
        for (float sa = 0, sb; sa < span; sa = sb) {
            /* invariant: f < iso on [0, sa] and f(sa) <= fa */
            float exit;
            float4 b = brick_at(&bk, u0, du, sa, &exit);
            if (b.y < iso && exit > sa) {
                sb = exit; /* no crossing in this brick: skip it */
                fa = b.y;
                continue;
            }
            /* the march step, or longer where the slope bound keeps f below iso */
            float safe = 0.999f * (iso - fa) / (b.z * per_s);
            sb = fmin(sa + fmax(march, fmin(safe, exit - sa)), span);
            float fb = field_value(&fd, samples, p + sb * d, 0);
            evals++;
            if (fb - iso < 0) {
                fa = fb;
                continue;
            }
            /* bisection: keep f(a) < iso <= f(b) */
            for (int it = 0; it < RB_MAX_BISECTIONS && (sb - sa) * per_s > RB_BRACKET; it++) {
                float sm = 0.5f * (sa + sb);
                if (field_value(&fd, samples, p + sm * d, 0) - iso >= 0) sb = sm;
                else sa = sm;
                evals++;
            }
            float s = 0.5f * (sa + sb);
            t = t0 + s;
            real g[3];
            field_value(&fd, samples, p + s * d, g);
            evals++;
            /* outward normal: towards lower f */
            n = normalize((float4)(-g[0], -g[1], -g[2], 0));
            kind = 1;
            break;
        }
    }
    px[6] = evals;
    if (!kind) return;
    /* Lambert + Blinn–Phong, light beside the eye, two-sided */
    float4 light = normalize(eye + 0.3f * right + 0.3f * up);
    float4 half_vec = normalize(light + eye);
    px[1] = kind;
    px[2] = t;
    px[3] = n.x;
    px[4] = n.y;
    px[5] = n.z;
    if (dot(n, eye) < 0) n = -n;
    float diffuse = fmax(dot(n, light), 0.0f);
    float specular = pow(fmax(dot(n, half_vec), 0.0f), 40.0f);
    px[0] = fmin(0.1f + 0.7f * diffuse + 0.3f * specular, 1.0f);
}
