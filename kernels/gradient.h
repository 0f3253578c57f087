/* Value and (unless grad is null) gradient, lattice units, the gradient by the mode
 * (RB_GRADIENT_* in reconstruct.h), written once for a value type RB_T and its reconstruction
 * RB_RECONSTRUCT_FN, as RB_GRADIENT_FN: reconstruct.h includes this file for real
 * (rb_reconstruct_gradient, from rb_reconstruct) and, in the points-as-lanes probe, for realv
 * (rb_reconstruct_points_gradient, from rb_reconstruct_points). No include guard. */
RB_INLINE RB_T RB_GRADIENT_FN(const rb_filter *f, const rb_grid *g, int gradient, RB_T ux,
                              RB_T uy, RB_T uz, RB_T *grad)
{
#ifdef RB_GRADIENT
    gradient = RB_GRADIENT; /* a program built for one mode folds the others away */
#endif
    if (!grad || gradient == RB_GRADIENT_EXACT) return RB_RECONSTRUCT_FN(f, g, ux, uy, uz, grad);
    RB_T v = RB_RECONSTRUCT_FN(f, g, ux, uy, uz, 0);
    long count = (long)g->nx * g->ny * g->nz;
    for (int a = 0; a < 3; a++) {
        if (gradient == RB_GRADIENT_LATTICE) { /* gradient volume a, after the samples */
            rb_grid volume = *g;
            volume.s += (a + 1) * count;
            grad[a] = RB_RECONSTRUCT_FN(f, &volume, ux, uy, uz, 0);
            continue;
        }
        real h = (real)0.5, dx = a == 0 ? h : 0, dy = a == 1 ? h : 0, dz = a == 2 ? h : 0;
        grad[a] = RB_RECONSTRUCT_FN(f, g, ux + dx, uy + dy, uz + dz, 0) -
                  RB_RECONSTRUCT_FN(f, g, ux - dx, uy - dy, uz - dz, 0);
    }
    return v;
}
