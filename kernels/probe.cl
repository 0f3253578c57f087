/* Point probe (SPEC §9): value and exact gradient of a reconstruction, or of the analytic
 * signal, at arbitrary world points. One work-item per point. Built with -DRB_FAMILY=id. */
#include "reconstruct.h"
#include "signals.h"

/* points: x,y,z per point (world); out: value, grad_x, grad_y, grad_z per point (world).
 * World position x maps to lattice position (x - origin) * inv_spacing. */
__kernel void probe(__global const float *samples, const int nx, const int ny, const int nz,
                    const int edge, __constant real *filter_words, const float4 origin,
                    const float4 inv_spacing, __global const float *points,
                    __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    real ux = (points[3 * i + 0] - origin.x) * inv_spacing.x;
    real uy = (points[3 * i + 1] - origin.y) * inv_spacing.y;
    real uz = (points[3 * i + 2] - origin.z) * inv_spacing.z;
    real g[3];
    real v = rb_reconstruct(&f, samples, nx, ny, nz, edge, ux, uy, uz, g);
    out[4 * i + 0] = v;
    out[4 * i + 1] = g[0] * inv_spacing.x;
    out[4 * i + 2] = g[1] * inv_spacing.y;
    out[4 * i + 3] = g[2] * inv_spacing.z;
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
