/* Resampling onto a new parallel lattice (SPEC §12): output sample j of axis a sits at input
 * lattice position u = offset[a] + j * step[a]. Two methods: resample_axis, one pass of the
 * separable method (one axis reconstructed, the others kept: three passes, O(r) work per
 * output sample and pass), and resample_brute (the 3D reconstruction at each output point,
 * O(r^3)). Built with the filter's options (rb_filter_build_options: the family, RB_TAPS)
 * and, where the device has fp64, -DRB_FP64 (then the sums and the passes between are double). */
#include "args.h"
#include "reconstruct.h"

/* params: offset x, y, z, then step x, y, z. */
inline real output_position(__constant real *params, int axis, int j)
{
    return params[axis] + j * params[3 + axis];
}

/* in: n.x * n.y * n.z values, x fastest; out: the same with n[axis] replaced by m. The taps of
 * output position j along the axis: samples index[j * RB_TAPS + t] with weights
 * weight[j * RB_TAPS + t] (the edge mode folded in), made once per position on the host from
 * the same filter definition: what makes the pass O(r). */
__kernel void resample_axis(__global const real *in, const int4 n, const int axis, const int m,
                            __global const int *index, __global const real *weight,
                            __global real *out)
{
    int at[3] = {get_global_id(0), get_global_id(1), get_global_id(2)};
    int dims[3] = {n.x, n.y, n.z};
    dims[axis] = m;
    if (at[0] >= dims[0] || at[1] >= dims[1] || at[2] >= dims[2]) return;
    long target = ((long)at[2] * dims[1] + at[1]) * dims[0] + at[0];
    long stride = axis == 0 ? 1 : (axis == 1 ? n.x : (long)n.x * n.y);
    int taps = at[axis] * RB_TAPS;
    at[axis] = 0;
    long line = ((long)at[2] * n.y + at[1]) * n.x + at[0];
    real sum = 0;
    for (int t = 0; t < RB_TAPS; t++) sum += weight[taps + t] * in[line + index[taps + t] * stride];
    out[target] = sum;
}

/* out: m.x * m.y * m.z values, x fastest. */
__kernel void resample_brute(__global const float *samples, const rb_lattice_arg lattice,
                             const int4 m, __constant real *params,
                             RB_CONSTANT const real *filter_words, __global real *out)
{
    int i = get_global_id(0), j = get_global_id(1), k = get_global_id(2);
    if (i >= m.x || j >= m.y || k >= m.z) return;
    rb_filter f = rb_filter_from_words(filter_words);
    rb_grid grid;
    rb_grid_of(&grid, samples, &lattice);
    out[((long)k * m.y + j) * m.x + i] =
        rb_reconstruct(&f, &grid, output_position(params, 0, i), output_position(params, 1, j),
                       output_position(params, 2, k), 0);
}
