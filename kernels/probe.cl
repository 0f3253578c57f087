/* Point probe (SPEC §9): value and exact gradient of a reconstruction, or of the analytic
 * signal, at arbitrary world points. One work-item per point. Built with the family's
 * options (rb_filter_build_options). */
#include "args.h"
#include "reconstruct.h"
#include "signals.h"

/* Lattice position of point i: world x maps to (x - origin) * inv_spacing. */
inline float4 lattice_position(__global const float *points, int i, const rb_lattice_arg *l)
{
    float4 x = (float4)(points[3 * i], points[3 * i + 1], points[3 * i + 2], 0);
    return (x - l->origin) * l->inv_spacing;
}

#ifdef RB_POINT_LANES
/* Sixteen points a work-item, as the lanes of realv (separable filters, reconstruct.h): the
 * lattice positions of points first .. first + 15, the last point repeated past the count. */
inline void lattice_positions(__global const float *points, int first, int count,
                              const rb_lattice_arg *l, realv *u)
{
    realv x, y, z;
    if (first + 16 <= count) { /* 48 floats in three loads, deinterleaved */
        __global const float *p = points + 3 * first;
        float16 a = vload16(0, p), b = vload16(1, p), c = vload16(2, p);
        x = (float16)(a.s0, a.s3, a.s6, a.s9, a.sc, a.sf, b.s2, b.s5, b.s8, b.sb, b.se, c.s1,
                      c.s4, c.s7, c.sa, c.sd);
        y = (float16)(a.s1, a.s4, a.s7, a.sa, a.sd, b.s0, b.s3, b.s6, b.s9, b.sc, b.sf, c.s2,
                      c.s5, c.s8, c.sb, c.se);
        z = (float16)(a.s2, a.s5, a.s8, a.sb, a.se, b.s1, b.s4, b.s7, b.sa, b.sd, c.s0, c.s3,
                      c.s6, c.s9, c.sc, c.sf);
    } else {
        float a[3][16];
        for (int p = 0; p < 16; p++)
            for (int c = 0; c < 3; c++) a[c][p] = points[3 * min(first + p, count - 1) + c];
        x = vload16(0, a[0]), y = vload16(0, a[1]), z = vload16(0, a[2]);
    }
    u[0] = (x - l->origin.x) * l->inv_spacing.x;
    u[1] = (y - l->origin.y) * l->inv_spacing.y;
    u[2] = (z - l->origin.z) * l->inv_spacing.z;
}

/* The reconstruction at the sixteen points from first: the value, and the gradient (world
 * units) into g unless g is null; in the loads-only bound kernel the value's gathers, summed. */
inline realv probe_points(RB_SAMPLES samples, const rb_lattice_arg *l,
                          RB_CONSTANT const real *filter_words, __global const float *points, int first,
                          int count, realv *g)
{
    rb_filter f = rb_filter_from_words(filter_words);
    realv u[3];
    lattice_positions(points, first, count, l, u);
    rb_grid grid;
    rb_grid_of(&grid, samples, l);
#ifdef RB_LOADS_ONLY
    if (!g) return rb_reconstruct_points_loads(&f, &grid, u[0], u[1], u[2]);
#endif
    realv v = rb_reconstruct_points_gradient(&f, &grid, l->gradient, u[0], u[1], u[2], g);
    if (g) g[0] *= l->inv_spacing.x, g[1] *= l->inv_spacing.y, g[2] *= l->inv_spacing.z;
    return v;
}

__kernel void probe(RB_SAMPLES samples, const rb_lattice_arg lattice,
                    RB_CONSTANT const real *filter_words, __global const float *points,
                    __global float *out, const int count)
{
    int first = 16 * get_global_id(0);
    if (first >= count) return;
    realv g[3];
    float o[4][16], q[64]; /* value, grad_x, grad_y, grad_z; then point by point */
    vstore16(probe_points(samples, &lattice, filter_words, points, first, count, g), 0, o[0]);
    for (int c = 0; c < 3; c++) vstore16(g[c], 0, o[1 + c]);
    for (int p = 0; p < 16; p++)
        for (int c = 0; c < 4; c++) q[4 * p + c] = o[c][p];
    if (first + 16 <= count) {
        for (int k = 0; k < 4; k++) vstore16(vload16(k, q), first / 4 + k, out);
        return;
    }
    for (int p = 0; first + p < count; p++) vstore4(vload4(p, q), first + p, out);
}

__kernel void probe_value(RB_SAMPLES samples, const rb_lattice_arg lattice,
                          RB_CONSTANT const real *filter_words, __global const float *points,
                          __global float *out, const int count)
{
    int first = 16 * get_global_id(0);
    if (first >= count) return;
    realv value = probe_points(samples, &lattice, filter_words, points, first, count, 0);
    if (first + 16 <= count) {
        vstore16(value, 0, out + first);
        return;
    }
    float v[16];
    vstore16(value, 0, v);
    for (int p = 0; first + p < count; p++) out[first + p] = v[p];
}
#else
/* points: x,y,z per point (world); out: value, grad_x, grad_y, grad_z per point (world).
 */
__kernel void probe(RB_SAMPLES samples, const rb_lattice_arg lattice,
                    RB_CONSTANT const real *filter_words, __global const float *points,
                    __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    float4 u = lattice_position(points, i, &lattice);
    real g[3];
    real v = RB_RECONSTRUCT_AT(&f, samples, &lattice, u.x, u.y, u.z, g);
    out[4 * i + 0] = v;
    out[4 * i + 1] = g[0] * lattice.inv_spacing.x;
    out[4 * i + 2] = g[1] * lattice.inv_spacing.y;
    out[4 * i + 3] = g[2] * lattice.inv_spacing.z;
}

/* Value only (out: one value per point): the gradient sums fold away at build time. */
__kernel void probe_value(RB_SAMPLES samples, const rb_lattice_arg lattice,
                          RB_CONSTANT const real *filter_words, __global const float *points,
                          __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    float4 u = lattice_position(points, i, &lattice);
#ifdef RB_LOADS_ONLY /* the loads-only bound (issue 8): the reconstruction's rows, summed */
    rb_grid grid;
    rb_grid_of(&grid, samples, &lattice);
    out[i] = rb_reconstruct_loads(&f, &grid, u.x, u.y, u.z);
#else
    out[i] = RB_RECONSTRUCT_AT(&f, samples, &lattice, u.x, u.y, u.z, 0);
#endif
}

#endif

/* The `exact` filter: the analytic signal (RB_SIGNAL_*) itself, no samples involved. */
__kernel void probe_exact(const int signal, const float p0, const float p1,
                          __global const float *points, __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    real g[3];
    real v = rb_signal_value(signal, p0, p1, points[3 * i], points[3 * i + 1],
                             points[3 * i + 2], g);
    out[4 * i + 0] = v;
    out[4 * i + 1] = g[0];
    out[4 * i + 2] = g[1];
    out[4 * i + 3] = g[2];
}
