/* One axis's taps and the stage every form of them ends in, written once for the type of a
 * tap's weight RB_T and of its lattice index RB_TI: real and int (one position: the host's
 * reference, the kernels' rows of taps and texture fetches), realv and intv (sixteen points as
 * the lanes, RB_POINT_LANES). reconstruct.h includes this file for each, naming the struct
 * RB_AXIS, the functions RB_FETCH_PAIR, RB_AXIS_CLAMP, RB_AXIS_EDGE and RB_AXIS_STAGE,
 * RB_AXIS_MAX (the taps the struct holds) and RB_CLAMP_INDEX (a tap's sample clamped into the
 * axis); this file undefines them at its end. A family's weights come from its own source (the
 * profile, or the tap polynomials: reconstruct.h's rb_axis_taps, rb_axis_row, rb_point_taps);
 * what is done to them after is here, once, so that a fix to it reaches every form. No include
 * guard. */

typedef struct {
    RB_TI first;                          /* the lattice index of tap 0 (rb_axis_span) */
    int count;                            /* taps: the span on the host, RB_TAPS in kernels */
    RB_TI index[RB_AXIS_MAX];             /* tap t's sample: first + t clamped into the lattice */
    RB_T w[RB_AXIS_MAX], dw[RB_AXIS_MAX]; /* tap t's weight and derivative (a row: every lane) */
} RB_AXIS;

/* The texture unit's linear fetch (CUDA programming guide, "Linear filtering"): taps
 * (2j, 2j + 1) of a position's span as one fetch of weight g = w0 + w1 at fraction a = w1 / g,
 * the fraction held in fixed point with 1/quantum steps (8 fractional bits: quantum 256;
 * rounded to nearest). For the tent the one pair is the trilinear fetch itself; for the cubic
 * B-spline the two pairs are Sigg & Hadwiger's fetches (GPU Gems 2, ch. 20), for the value and
 * for the derivative alike. A pair that sums to 0 (the tent's derivative, a difference) no
 * fetch forms: it stays exact (and divides by 1, not 0). */
RB_INLINE void RB_FETCH_PAIR(RB_T *w0, RB_T *w1, real quantum)
{
    RB_T g = *w0 + *w1, a = round(*w1 / (g != 0 ? g : (RB_T)1) * quantum) / quantum;
    *w0 = g != 0 ? g - g * a : *w0;
    *w1 = g != 0 ? g * a : *w1;
}

/* Every tap's sample index, first + t clamped into the n samples of the axis (both edge
 * modes: the zero edge's taps outside weigh 0, RB_AXIS_STAGE). */
RB_INLINE void RB_AXIS_CLAMP(RB_AXIS *a, int n)
{
    for (int t = 0; t < RB_SPAN_COUNT(a->count); t++) a->index[t] = RB_CLAMP_INDEX(a->first + t, n);
}

/* 0 for the weights and derivatives of the taps the zero edge drops (those outside the n
 * samples of the axis). */
RB_INLINE void RB_AXIS_EDGE(int n, int edge, RB_AXIS *a)
{
    for (int t = 0; edge == RB_EDGE_ZERO && t < RB_SPAN_COUNT(a->count); t++) {
        RB_TI k = a->first + t, outside = k < 0 || k >= n;
        a->w[t] = outside ? (RB_T)0 : a->w[t];
        a->dw[t] = outside ? (RB_T)0 : a->dw[t];
    }
}

/* The weights and derivatives of a->count taps from a->first, as the family's source left
 * them, made the reconstruction's: divided by their sum where the filter is normalised by sum
 * and sum_taps is set (the kernels' sources give norm h, and a position's taps are every m the
 * support reaches, so their sum is S(x); the host's rb_filter_weight divides by S itself),
 * the derivatives by the quotient rule; paired into 8-bit fetches (rb_fetch_pair; a last odd
 * tap has no partner and stays); then the edge (RB_AXIS_EDGE), after the pairing, as the
 * texture unit reads its border. */
RB_INLINE void RB_AXIS_STAGE(const rb_filter *f, int sum_taps, int n, int edge, RB_AXIS *a)
{
    const int count = RB_SPAN_COUNT(a->count); /* in kernels RB_TAPS: the loops unroll */
    if (sum_taps && f->by_sum != 0) {
        RB_T sum = 0, dsum = 0;
        for (int t = 0; t < count; t++) sum += a->w[t], dsum += a->dw[t];
        for (int t = 0; t < count; t++) {
            a->w[t] /= sum;
            a->dw[t] = (a->dw[t] - a->w[t] * dsum) / sum;
        }
    }
    for (int t = 0; f->fetch != 0 && t + 1 < count; t += 2) {
        RB_FETCH_PAIR(&a->w[t], &a->w[t + 1], f->fetch);
        RB_FETCH_PAIR(&a->dw[t], &a->dw[t + 1], f->fetch);
    }
    RB_AXIS_EDGE(n, edge, a);
}

#undef RB_AXIS_MAX
#undef RB_T
#undef RB_TI
#undef RB_AXIS
#undef RB_FETCH_PAIR
#undef RB_AXIS_CLAMP
#undef RB_AXIS_EDGE
#undef RB_AXIS_STAGE
#undef RB_CLAMP_INDEX
