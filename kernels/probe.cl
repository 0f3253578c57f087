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

/* points: x,y,z per point (world); out: value, grad_x, grad_y, grad_z per point (world).
 */
__kernel void probe(__global const float *samples, const rb_lattice_arg lattice,
                    __constant real *filter_words, __global const float *points,
                    __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    float4 u = lattice_position(points, i, &lattice);
    real g[3];
    real v = rb_reconstruct(&f, samples, lattice.n.x, lattice.n.y, lattice.n.z, lattice.edge,
                            u.x, u.y, u.z, g);
    out[4 * i + 0] = v;
    out[4 * i + 1] = g[0] * lattice.inv_spacing.x;
    out[4 * i + 2] = g[1] * lattice.inv_spacing.y;
    out[4 * i + 3] = g[2] * lattice.inv_spacing.z;
}

/* Value only (out: one value per point): the gradient sums fold away at build time. */
__kernel void probe_value(__global const float *samples, const rb_lattice_arg lattice,
                          __constant real *filter_words, __global const float *points,
                          __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    float4 u = lattice_position(points, i, &lattice);
    int4 n = lattice.n;
#ifdef RB_LOADS_ONLY /* the loads-only bound (issue 8): the reconstruction's rows, summed */
    out[i] = rb_reconstruct_loads(&f, samples, n.x, n.y, n.z, lattice.edge, u.x, u.y, u.z);
#else
    out[i] = rb_reconstruct(&f, samples, n.x, n.y, n.z, lattice.edge, u.x, u.y, u.z, 0);
#endif
}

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
