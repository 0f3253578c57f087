/* Reconstruction by convolution of the samples with a catalogue filter (paper §2, §6.2):
 * value and exact gradient (convolution with the filter's derivative) at any point, shared
 * by the host reference and the kernels. Positions are in lattice index units (sample i of
 * an axis sits at u = i); gradients come back in the same units. */
#ifndef RB_RECONSTRUCT_H
#define RB_RECONSTRUCT_H

#include "filters.h"

/* The samples as the kernels read them (issue 17): floats, or in a program built with
 * -DRB_STORED=uchar|ushort -DRB_STORED_LO=lo -DRB_STORED_STEP=step the integers q of u8 or u16
 * storage, each read as lo + step q (RB_DECODE: one number, RB_DECODE_V: a vector of them). */
#if defined(__OPENCL_C_VERSION__) && defined(RB_STORED)
typedef RB_STORED rb_sample;
#define RB_DECODE(q) ((real)RB_STORED_LO + (real)RB_STORED_STEP * (real)(q))
#define RB_DECODE_V(v) ((real)RB_STORED_LO + (real)RB_STORED_STEP * (v))
#else
typedef float rb_sample;
#define RB_DECODE(q) (q)
#define RB_DECODE_V(v) (v)
#endif

#define RB_EDGE_ZERO 0  /* samples outside the lattice read as 0 (the paper's edge) */
#define RB_EDGE_CLAMP 1 /* samples outside the lattice repeat the nearest edge sample */

/* How the gradient is computed (issue 16; Moller et al., IEEE TVCG 1997): exact, the
 * convolution with the filter's derivative; central, differences of the reconstruction at
 * +-1/2 sample along each axis (six more values, what most GPU ray casters do); lattice, three
 * gradient volumes of central differences of the samples, stored after the samples (count
 * apart) and reconstructed with the same filter (what precomputed-gradient renderers do). A
 * program built with -DRB_GRADIENT=mode folds the choice. */
#define RB_GRADIENT_EXACT 0
#define RB_GRADIENT_CENTRAL 1
#define RB_GRADIENT_LATTICE 2

/* Kernels are built with RB_TAPS, the most taps the filter has per axis (ceil(2r)), so
 * every loop has a trip count known at build time and unrolls; the taps beyond a position's
 * own span have |u - k| >= r and weigh exactly 0. The host loops over the span itself. */
#ifdef RB_TAPS
#define RB_SPAN_COUNT(count) ((void)(count), RB_TAPS)
#else
#define RB_SPAN_COUNT(count) (count)
#endif

/* The lattice indices whose samples reach position u along one axis, those within the
 * support, |u - k - center| < radius. A position far outside is moved by a whole number of
 * samples to just beyond the reach of the lattice (*u is updated), which changes nothing in
 * either edge mode and keeps indices small. Writes the first index and returns the count
 * (<= RB_MAX_TAPS). */
RB_INLINE int rb_axis_span(const rb_filter *f, real *u, int n, int *first)
{
    real radius = f->radius, lo = f->center - radius - 1, hi = n + f->center + radius;
    if (*u < lo || *u > hi) *u = floor(*u < lo ? lo : hi) + (*u - floor(*u));
    int k0 = (int)floor(*u - f->center - radius) + 1;
    int k1 = (int)ceil(*u - f->center + radius) - 1;
    *first = k0;
    return RB_SPAN_COUNT(k1 - k0 + 1);
}

/* Index of tap k on an axis of n samples, and whether its sample counts (zero edge mode
 * drops samples outside the lattice; clamp mode repeats the edge). */
RB_INLINE int rb_tap_index(int k, int n, int edge, real *keep)
{
    *keep = (edge == RB_EDGE_ZERO && (k < 0 || k >= n)) ? 0 : 1;
    return k < 0 ? 0 : (k >= n ? n - 1 : k);
}

/* The texture unit's linear fetch (issue 17; CUDA programming guide, "Linear filtering"):
 * taps (2j, 2j + 1) of a position's span as one fetch of weight g = w0 + w1 at fraction
 * a = w1 / g, the fraction held in fixed point with 1/quantum steps (8 fractional bits:
 * quantum 256; rounded to nearest). For the tent the one pair is the trilinear fetch itself;
 * for the cubic B-spline the two pairs are Sigg & Hadwiger's fetches (GPU Gems 2, ch. 20), for
 * the value and for the derivative alike. A pair that sums to 0 (the tent's derivative, a
 * difference) no fetch forms: it stays exact. Taps beyond the span weigh 0 in both. */
RB_INLINE void rb_fetch_pair(real *w0, real *w1, real quantum)
{
    real g = *w0 + *w1;
    if (g == 0) return;
    real a = round(*w1 / g * quantum) / quantum;
    *w0 = g - g * a;
    *w1 = g * a;
}

/* The pairs of count taps' weights and derivatives (count even: a tap beyond the span 0). */
RB_INLINE void rb_fetch_pairs(real *w, real *dw, int count, real quantum)
{
    for (int t = 0; t + 1 < count; t += 2) {
        rb_fetch_pair(&w[t], &w[t + 1], quantum);
        rb_fetch_pair(&dw[t], &dw[t + 1], quantum);
    }
}

/* Kernels built for a family with tap polynomials (RB_TAP_POLY, rb_filter_tap_table) weigh
 * each tap by its polynomial of the position's fraction: a piecewise polynomial's best-known
 * form (each weight once per axis, Horner's rule, no pieces to select), unless built with
 * RB_GENERAL_WEIGHTS (the `-general` jobs, which measure what it saves) to take the profile
 * at every tap. */
#if defined(RB_TAP_POLY) && !defined(RB_GENERAL_WEIGHTS)
#define RB_TAP_FORM
#endif

/* The fraction of position u whose first tap is first (rb_axis_span): u - center - radius
 * less its floor, first - 1. */
#define RB_TAP_PHASE(f, u, first) ((u) - (f)->center - (f)->radius - ((first) - 1))

#ifdef RB_LANES
/* Kernels: a row of taps along x as one vector (the lanes beyond a position's span weigh
 * exactly 0, like the taps beyond it in the host's loops). */
#if RB_LANES == 4
#define RB_LANE_IDS ((realv)(0, 1, 2, 3))
#elif RB_LANES == 8
#define RB_LANE_IDS ((realv)(0, 1, 2, 3, 4, 5, 6, 7))
#else
#define RB_LANE_IDS ((realv)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#endif

RB_INLINE real rb_lane_sum(realv v)
{
    real a[RB_LANES], sum = 0;
    RB_VSTORE(v, 0, a);
    for (int i = 0; i < RB_LANES; i++) sum += a[i];
    return sum;
}

/* Samples first .. first + RB_LANES - 1 of an x row under the edge mode: one contiguous
 * load where they all lie inside the lattice. */
RB_INLINE realv rb_row(const RB_GLOBAL rb_sample *row, int first, int n, int edge)
{
#ifdef RB_NO_LOADS
    /* The arithmetic-only bound kernel (issue 8): samples made from the point's first x
     * index and the lane, nothing loaded; the sums over the rows stay (no fast math, so
     * they cannot be reassociated away). */
    (void)row, (void)n, (void)edge;
    return (realv)(real)first + RB_LANE_IDS;
#else
    if (first >= 0 && first + RB_LANES <= n) return RB_DECODE_V(RB_TO_REALV(RB_VLOAD(0, row + first)));
    float a[RB_LANES];
    for (int t = 0; t < RB_LANES; t++) {
        real keep;
        int i = rb_tap_index(first + t, n, edge, &keep);
        a[t] = keep * RB_DECODE(row[i]);
    }
    return RB_TO_REALV(RB_VLOAD(0, a));
#endif
}

/* The x row of taps x0 .. x0 + RB_LANES - 1 at lattice row (y, z), under the edge mode; inside
 * (a constant at every call, so that it folds): the row is known to lie inside the lattice. */
RB_INLINE realv rb_lattice_row(const RB_GLOBAL rb_sample *s, int x0, int y, int z, int nx, int ny,
                               int nz, int edge, int inside)
{
#ifndef RB_NO_LOADS
    if (inside) return RB_DECODE_V(RB_TO_REALV(RB_VLOAD(0, s + ((long)z * ny + y) * nx + x0)));
#else
    (void)inside; /* no loads: every row the same way */
#endif
    real ky, kz;
    int iy = rb_tap_index(y, ny, edge, &ky), iz = rb_tap_index(z, nz, edge, &kz);
    return rb_row(s + ((long)iz * ny + iy) * nx, x0, nx, edge) * (kz * ky);
}

/* Whether the rows x0 .. x0 + RB_LANES - 1 at y0 .., z0 .. (RB_TAPS each) all lie inside
 * the lattice: the common case, whose sums then run without edge handling. The callers call
 * their sum once with inside = 1 and once with 0, so that each copy folds. */
RB_INLINE int rb_taps_inside(int x0, int y0, int z0, int nx, int ny, int nz)
{
    return x0 >= 0 && x0 + RB_LANES <= nx && y0 >= 0 && y0 + RB_TAPS <= ny && z0 >= 0 &&
           z0 + RB_TAPS <= nz;
}

/* The rows of taps, summed. */
RB_INLINE real rb_rows_sum(const RB_GLOBAL rb_sample *s, int nx, int ny, int nz, int edge,
                           int inside, int x0, int y0, int z0)
{
    realv sum = 0;
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++)
            sum += rb_lattice_row(s, x0, y0 + b, z0 + c, nx, ny, nz, edge, inside);
    return rb_lane_sum(sum);
}

/* The loads-only bound kernel (issue 8): every row the reconstruction reads, at the same
 * addresses, only summed (spherical filters: every row of the cube, the ball's a subset). */
RB_INLINE real rb_reconstruct_loads(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                    int nx, int ny, int nz, int edge,
                                    real ux, real uy, real uz)
{
    int x0, y0, z0;
    rb_axis_span(f, &ux, nx, &x0);
    rb_axis_span(f, &uy, ny, &y0);
    rb_axis_span(f, &uz, nz, &z0);
    if (rb_taps_inside(x0, y0, z0, nx, ny, nz)) return rb_rows_sum(s, nx, ny, nz, edge, 1, x0, y0, z0);
    return rb_rows_sum(s, nx, ny, nz, edge, 0, x0, y0, z0);
}

#ifdef RB_TAP_FORM
/* The last tap's share at fraction phi: 0 below the table's start word, where that tap lies
 * beyond the support (a support of width 2r not whole). */
#define RB_TAP_LAST_KEEPS(f, phi) ((phi) >= (f)->taps[RB_TAP_POLY * RB_TAP_STRIDE])

/* A row of taps' weights and derivatives at fraction phi from their polynomials in phi - 1/2,
 * the taps beyond the filter's 0 (the table's zeros). */
RB_INLINE realv rb_tap_row(const rb_filter *f, real phi, realv *dw)
{
    real psi = phi - (real)0.5;
    realv w = RB_VLOAD(0, f->taps + (RB_TAP_POLY - 1) * RB_TAP_STRIDE), d = 0;
    for (int k = RB_TAP_POLY - 2; k >= 0; k--) {
        d = d * psi + w;
        w = w * psi + RB_VLOAD(0, f->taps + k * RB_TAP_STRIDE);
    }
    if (!RB_TAP_LAST_KEEPS(f, phi)) {
        realv keep = RB_LANE_IDS == (realv)(RB_TAPS - 1) ? (realv)0 : (realv)1;
        w *= keep;
        d *= keep;
    }
    *dw = d;
    return w;
}
#endif

/* Weights (and derivatives) of the taps first, first + 1, ... at u along one axis; a filter
 * normalised by sum divides them by their sum, the derivatives by the quotient rule. */
RB_INLINE realv rb_axis_weights_v(const rb_filter *f, real u, int n, int *first, realv *dw)
{
    rb_axis_span(f, &u, n, first);
#ifdef RB_TAP_FORM
    realv w = rb_tap_row(f, RB_TAP_PHASE(f, u, (real)*first), dw);
#else
    realv w = rb_filter_weights(f, u - ((real)*first + RB_LANE_IDS), dw);
#endif
    if (f->by_sum != 0) {
        real sum = rb_lane_sum(w), dsum = rb_lane_sum(*dw);
        w /= sum;
        *dw = (*dw - w * dsum) / sum;
    }
    if (f->fetch != 0) {
        real a[RB_LANES], da[RB_LANES];
        RB_VSTORE(w, 0, a);
        RB_VSTORE(*dw, 0, da);
        rb_fetch_pairs(a, da, RB_LANES, f->fetch);
        w = RB_VLOAD(0, a);
        *dw = RB_VLOAD(0, da);
    }
    return w;
}

/* Separable sum: per x lane, the samples weighted along y and z (and by their
 * derivatives), then along x. */
RB_INLINE real rb_separable_sum(const RB_GLOBAL rb_sample *s, int nx, int ny, int nz, int edge,
                                int inside, int x0, int y0, int z0, realv wx, realv dxv, const real *wy,
                                const real *dy, const real *wz, const real *dz, real *grad)
{
    realv acc = 0, acc_dy = 0, acc_dz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        for (int b = 0; b < RB_TAPS; b++) {
            realv row = rb_lattice_row(s, x0, y0 + b, z0 + c, nx, ny, nz, edge, inside);
            acc += (wz[c] * wy[b]) * row;
            acc_dy += (wz[c] * dy[b]) * row;
            acc_dz += (dz[c] * wy[b]) * row;
        }
    }
    if (grad) {
        grad[0] = rb_lane_sum(dxv * acc);
        grad[1] = rb_lane_sum(wx * acc_dy);
        grad[2] = rb_lane_sum(wx * acc_dz);
    }
    return rb_lane_sum(wx * acc);
}

RB_INLINE real rb_reconstruct_separable(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                        int nx, int ny, int nz, int edge,
                                        real ux, real uy, real uz, real *grad)
{
    int x0, y0, z0;
    realv dxv, dyv, dzv, wx = rb_axis_weights_v(f, ux, nx, &x0, &dxv);
    real wy[RB_LANES], wz[RB_LANES], dy[RB_LANES], dz[RB_LANES];
    RB_VSTORE(rb_axis_weights_v(f, uy, ny, &y0, &dyv), 0, wy);
    RB_VSTORE(rb_axis_weights_v(f, uz, nz, &z0, &dzv), 0, wz);
    RB_VSTORE(dyv, 0, dy);
    RB_VSTORE(dzv, 0, dz);
    if (rb_taps_inside(x0, y0, z0, nx, ny, nz))
        return rb_separable_sum(s, nx, ny, nz, edge, 1, x0, y0, z0, wx, dxv, wy, dy, wz, dz, grad);
    return rb_separable_sum(s, nx, ny, nz, edge, 0, x0, y0, z0, wx, dxv, wy, dy, wz, dz, grad);
}

/* Spherical sum over the rows of taps that reach the ball. */
RB_INLINE real rb_spherical_sum(const rb_filter *f, const RB_GLOBAL rb_sample *s, int nx, int ny,
                                int nz, int edge, int inside, int x0, int y0, int z0, real ux,
                                real uy, real uz, real *grad)
{
    realv ex = ux - ((real)x0 + RB_LANE_IDS), ex2 = ex * ex;
    realv v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        real ez = uz - (real)(z0 + c);
        for (int b = 0; b < RB_TAPS; b++) {
            real ey = uy - (real)(y0 + b), eyz2 = ey * ey + ez * ez;
            if (eyz2 >= f->radius * f->radius) continue; /* the row misses the ball */
            realv sample = rb_lattice_row(s, x0, y0 + b, z0 + c, nx, ny, nz, edge, inside);
            /* beyond the radius the profile is 0 */
            realv r = sqrt(ex2 + eyz2), dw;
            v += rb_filter_weights(f, r, &dw) * sample;
            realv g = r > 0 ? dw * sample / r : 0;
            gx += g * ex;
            gy += g * ey;
            gz += g * ez;
        }
    }
    if (grad) {
        grad[0] = rb_lane_sum(gx);
        grad[1] = rb_lane_sum(gy);
        grad[2] = rb_lane_sum(gz);
    }
    return rb_lane_sum(v);
}

RB_INLINE real rb_reconstruct_spherical(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                        int nx, int ny, int nz, int edge,
                                        real ux, real uy, real uz, real *grad)
{
    int x0, y0, z0;
    rb_axis_span(f, &ux, nx, &x0);
    rb_axis_span(f, &uy, ny, &y0);
    rb_axis_span(f, &uz, nz, &z0);
    if (rb_taps_inside(x0, y0, z0, nx, ny, nz))
        return rb_spherical_sum(f, s, nx, ny, nz, edge, 1, x0, y0, z0, ux, uy, uz, grad);
    return rb_spherical_sum(f, s, nx, ny, nz, edge, 0, x0, y0, z0, ux, uy, uz, grad);
}
#else
/* Per-axis weights of a separable filter at u: weight w, derivative dw and sample index of
 * every tap. Returns the tap count. */
RB_INLINE int rb_axis_weights(const rb_filter *f, real u, int n, int edge,
                              int *idx, real *w, real *dw)
{
    int k0, count = rb_axis_span(f, &u, n, &k0);
    for (int t = 0; t < count; t++) w[t] = rb_filter_weight(f, u - (real)(k0 + t), &dw[t]);
    if (f->fetch != 0) {
        w[count] = dw[count] = 0; /* an odd span's last pair */
        rb_fetch_pairs(w, dw, count + 1, f->fetch);
    }
    for (int t = 0; t < count; t++) {
        real keep;
        idx[t] = rb_tap_index(k0 + t, n, edge, &keep);
        w[t] *= keep;
        dw[t] *= keep;
    }
    return count;
}

/* Separable filter: sum over the per-axis taps, 4 + 4 + 4 weight evaluations for a cubic
 * rather than 64. */
RB_INLINE real rb_reconstruct_separable(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                        int nx, int ny, int nz, int edge,
                                        real ux, real uy, real uz, real *grad)
{
    int ix[RB_MAX_TAPS], iy[RB_MAX_TAPS], iz[RB_MAX_TAPS];
    real wx[RB_MAX_TAPS], wy[RB_MAX_TAPS], wz[RB_MAX_TAPS];
    real dx[RB_MAX_TAPS], dy[RB_MAX_TAPS], dz[RB_MAX_TAPS];
    int cx = rb_axis_weights(f, ux, nx, edge, ix, wx, dx);
    int cy = rb_axis_weights(f, uy, ny, edge, iy, wy, dy);
    int cz = rb_axis_weights(f, uz, nz, edge, iz, wz, dz);
    real v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < cz; c++) {
        for (int b = 0; b < cy; b++) {
            const RB_GLOBAL rb_sample *row = s + ((long)iz[c] * ny + iy[b]) * nx;
            real sx = 0, dsx = 0;
            for (int a = 0; a < cx; a++) {
                real sample = row[ix[a]];
                sx += wx[a] * sample;
                dsx += dx[a] * sample;
            }
            v += wz[c] * wy[b] * sx;
            gx += wz[c] * wy[b] * dsx;
            gy += wz[c] * dy[b] * sx;
            gz += dz[c] * wy[b] * sx;
        }
    }
    if (grad) { grad[0] = gx; grad[1] = gy; grad[2] = gz; }
    return v;
}

/* Spherical filter: every sample of the (2r)^3 neighbourhood within distance r. */
RB_INLINE real rb_reconstruct_spherical(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                        int nx, int ny, int nz, int edge,
                                        real ux, real uy, real uz, real *grad)
{
    int x0, y0, z0;
    int cx = rb_axis_span(f, &ux, nx, &x0);
    int cy = rb_axis_span(f, &uy, ny, &y0);
    int cz = rb_axis_span(f, &uz, nz, &z0);
    real r2max = f->radius * f->radius;
    real v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < cz; c++) {
        real kz, ez = uz - (real)(z0 + c);
        int iz = rb_tap_index(z0 + c, nz, edge, &kz);
        for (int b = 0; b < cy; b++) {
            real ky, ey = uy - (real)(y0 + b);
            int iy = rb_tap_index(y0 + b, ny, edge, &ky);
            for (int a = 0; a < cx; a++) {
                real kx, ex = ux - (real)(x0 + a);
                int ix = rb_tap_index(x0 + a, nx, edge, &kx);
                real r2 = ex * ex + ey * ey + ez * ez;
                if (r2 >= r2max) continue;
                real r = sqrt(r2), dw;
                real sample = kx * ky * kz * s[((long)iz * ny + iy) * nx + ix];
                v += rb_filter_weight(f, r, &dw) * sample;
                /* grad of h_r(|e|) is h_r'(r) e / r; zero at the centre (h_r'(0) = 0) */
                real g = r > 0 ? dw * sample / r : 0;
                gx += g * ex; gy += g * ey; gz += g * ez;
            }
        }
    }
    if (grad) { grad[0] = gx; grad[1] = gy; grad[2] = gz; }
    return v;
}

#endif

#if defined(RB_POINT_LANES) && !defined(RB_FP64)
/* Sixteen points as the lanes (issue 15): the separable probe with every operation across
 * points, as a C loop under `omp simd` has it, rather than across the taps of a row (which
 * leaves lanes idle beyond the filter's taps: 2 of 4 for the tent). Each tap is a gather of
 * sixteen samples. */
typedef int16 intv;

/* The first lattice index whose sample reaches each lane's u along one axis, u moved as
 * rb_axis_span moves it (*u updated). */
RB_INLINE intv rb_point_first(const rb_filter *f, realv *u, int n)
{
    real radius = f->radius, lo = f->center - radius - 1, hi = n + f->center + radius;
    realv fraction = *u - floor(*u);
    *u = *u < lo ? floor(lo) + fraction : (*u > hi ? floor(hi) + fraction : *u);
    return convert_int16(floor(*u - f->center - radius)) + 1;
}

#ifdef RB_TAP_FORM
/* Tap t's weight and derivative at sixteen fractions phi from its polynomial. */
RB_INLINE realv rb_tap_points(const rb_filter *f, int t, realv phi, realv *dw)
{
    realv psi = phi - (real)0.5, w = f->taps[(RB_TAP_POLY - 1) * RB_TAP_STRIDE + t], d = 0;
    for (int k = RB_TAP_POLY - 2; k >= 0; k--) {
        d = d * psi + w;
        w = w * psi + f->taps[k * RB_TAP_STRIDE + t];
    }
    if (t == RB_TAPS - 1) {
        realv keep = RB_TAP_LAST_KEEPS(f, phi) ? (realv)1 : (realv)0;
        w *= keep;
        d *= keep;
    }
    *dw = d;
    return w;
}
#endif

/* rb_fetch_pair for sixteen points. */
RB_INLINE void rb_fetch_pair_v(realv *w0, realv *w1, real quantum)
{
    realv g = *w0 + *w1, a = round(*w1 / g * quantum) / quantum;
    *w0 = g != 0 ? g - g * a : *w0;
    *w1 = g != 0 ? g * a : *w1;
}

/* The taps' indices along one axis, clamped into the lattice; with w, their weights and
 * derivatives (0 for a sample the zero edge drops). */
RB_INLINE void rb_point_axis(const rb_filter *f, realv u, int n, int edge, intv *index,
                             realv *w, realv *dw)
{
    intv first = rb_point_first(f, &u, n);
#ifdef RB_TAP_FORM
    realv phi = RB_TAP_PHASE(f, u, convert_float16(first));
#endif
    for (int t = 0; t < RB_TAPS; t++) {
#ifdef RB_PADDED /* the samples inside a border of RB_PADDED that holds the edge mode's */
        index[t] = first + (t + RB_PADDED); /* (probe.c: padded) */
#else
        /* min and max, not clamp(intv, int, int): Oclgrind 21.10 gets that one wrong */
        index[t] = min(max(first + t, (intv)0), (intv)(n - 1));
#endif
#ifdef RB_TAP_FORM
        if (w) w[t] = rb_tap_points(f, t, phi, &dw[t]);
#else
        if (w) w[t] = rb_filter_weights(f, u - convert_float16(first + t), &dw[t]);
#endif
    }
    if (w && f->by_sum != 0) { /* normalised by sum, as rb_axis_weights_v */
        realv sum = 0, dsum = 0;
        for (int t = 0; t < RB_TAPS; t++) sum += w[t], dsum += dw[t];
        for (int t = 0; t < RB_TAPS; t++) {
            w[t] /= sum;
            dw[t] = (dw[t] - w[t] * dsum) / sum;
        }
    }
    for (int t = 0; w && f->fetch != 0 && t + 1 < RB_TAPS; t += 2) {
        rb_fetch_pair_v(&w[t], &w[t + 1], f->fetch);
        rb_fetch_pair_v(&dw[t], &dw[t + 1], f->fetch);
    }
#ifdef RB_PADDED
    edge = RB_EDGE_CLAMP; /* the border holds the zero edge's zeros */
#endif
    for (int t = 0; w && edge == RB_EDGE_ZERO && t < RB_TAPS; t++) {
        intv k = first + t, outside = k < 0 || k >= n;
        w[t] = outside ? (realv)0 : w[t];
        dw[t] = outside ? (realv)0 : dw[t];
    }
}

/* Sixteen samples at the addresses; in the arithmetic-only bound kernel (RB_NO_LOADS) numbers
 * made from the addresses instead, nothing loaded. */
RB_INLINE realv rb_gather(const RB_GLOBAL rb_sample *s, intv a)
{
#ifdef RB_NO_LOADS
    (void)s;
    return convert_float16(a);
#else
#define RB_AT(i) ((real)s[a.i])
    return RB_DECODE_V((realv)(RB_AT(s0), RB_AT(s1), RB_AT(s2), RB_AT(s3), RB_AT(s4), RB_AT(s5),
                               RB_AT(s6), RB_AT(s7), RB_AT(s8), RB_AT(s9), RB_AT(sa), RB_AT(sb),
                               RB_AT(sc), RB_AT(sd), RB_AT(se), RB_AT(sf)));
#undef RB_AT
#endif
}

/* Sixteen samples, at at[p] + offset (RB_NO_LOADS: numbers made from the addresses): on
 * padded samples (RB_PADDED) each tap of a point lies at its first sample plus an offset that
 * is the same for all sixteen, so each point's address is made once, as a C loop's pointer,
 * not a lane of an index vector taken out at every tap. */
RB_INLINE realv rb_gather_at(const RB_GLOBAL rb_sample *s, const int *at, int offset)
{
#ifdef RB_NO_LOADS
    (void)s;
    return convert_float16(vload16(0, at) + offset);
#else
    const RB_GLOBAL rb_sample *p = s + offset;
#define RB_AT(i) ((real)p[at[i]])
    return RB_DECODE_V((realv)(RB_AT(0), RB_AT(1), RB_AT(2), RB_AT(3), RB_AT(4), RB_AT(5),
                               RB_AT(6), RB_AT(7), RB_AT(8), RB_AT(9), RB_AT(10), RB_AT(11),
                               RB_AT(12), RB_AT(13), RB_AT(14), RB_AT(15)));
#undef RB_AT
#endif
}

/* Value (and gradient, lattice units, unless grad is null) of sixteen points: the samples
 * weighted along x, then y, then z, each stage carrying the derivatives taken so far. */
RB_INLINE realv rb_reconstruct_points(const rb_filter *f, const RB_GLOBAL rb_sample *s, int nx,
                                      int ny, int nz, int edge, realv ux, realv uy, realv uz,
                                      realv *grad)
{
    intv ix[RB_TAPS], iy[RB_TAPS], iz[RB_TAPS];
    realv wx[RB_TAPS], wy[RB_TAPS], wz[RB_TAPS], dx[RB_TAPS], dy[RB_TAPS], dz[RB_TAPS];
    rb_point_axis(f, ux, nx, edge, ix, wx, dx);
    rb_point_axis(f, uy, ny, edge, iy, wy, dy);
    rb_point_axis(f, uz, nz, edge, iz, wz, dz);
#ifdef RB_PADDED /* rb_gather_at */
    nx += 2 * RB_PADDED, ny += 2 * RB_PADDED;
    int at[16];
    vstore16((iz[0] * ny + iy[0]) * nx + ix[0], 0, at);
#endif
    realv v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        realv vy = 0, dxy = 0, dyy = 0;
        for (int b = 0; b < RB_TAPS; b++) {
#ifndef RB_PADDED
            intv row = (iz[c] * ny + iy[b]) * nx;
#endif
            realv sx = 0, dsx = 0;
            for (int a = 0; a < RB_TAPS; a++) {
#ifdef RB_PADDED
                realv sample = rb_gather_at(s, at, (c * ny + b) * nx + a);
#else
                realv sample = rb_gather(s, row + ix[a]);
#endif
                sx += wx[a] * sample;
                if (grad) dsx += dx[a] * sample;
            }
            vy += wy[b] * sx;
            if (grad) dxy += wy[b] * dsx, dyy += dy[b] * sx;
        }
        v += wz[c] * vy;
        if (grad) gx += wz[c] * dxy, gy += wz[c] * dyy, gz += dz[c] * vy;
    }
    if (grad) grad[0] = gx, grad[1] = gy, grad[2] = gz;
    return v;
}

/* The loads-only bound kernel of it: the same gathers, only summed. */
RB_INLINE realv rb_reconstruct_points_loads(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                                            int nx, int ny, int nz, realv ux, realv uy, realv uz)
{
    intv ix[RB_TAPS], iy[RB_TAPS], iz[RB_TAPS];
    rb_point_axis(f, ux, nx, 0, ix, 0, 0);
    rb_point_axis(f, uy, ny, 0, iy, 0, 0);
    rb_point_axis(f, uz, nz, 0, iz, 0, 0);
    realv sum = 0;
#ifdef RB_PADDED
    nx += 2 * RB_PADDED, ny += 2 * RB_PADDED;
    int at[16];
    vstore16((iz[0] * ny + iy[0]) * nx + ix[0], 0, at);
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++)
            for (int a = 0; a < RB_TAPS; a++) sum += rb_gather_at(s, at, (c * ny + b) * nx + a);
#else
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++)
            for (int a = 0; a < RB_TAPS; a++) sum += rb_gather(s, (iz[c] * ny + iy[b]) * nx + ix[a]);
#endif
    return sum;
}
#endif

/* Value of the reconstruction at lattice position (ux, uy, uz); its gradient into grad
 * (lattice units) unless grad is null. */
RB_INLINE real rb_reconstruct(const rb_filter *f, const RB_GLOBAL rb_sample *s,
                              int nx, int ny, int nz, int edge,
                              real ux, real uy, real uz, real *grad)
{
    if (rb_family_symmetry(f->family) == RB_SPHERICAL)
        return rb_reconstruct_spherical(f, s, nx, ny, nz, edge, ux, uy, uz, grad);
    return rb_reconstruct_separable(f, s, nx, ny, nz, edge, ux, uy, uz, grad);
}

/* The value and gradient by the gradient mode, for one point and for sixteen as lanes. */
#define RB_T real
#define RB_GRADIENT_FN rb_reconstruct_gradient
#define RB_RECONSTRUCT_FN rb_reconstruct
#include "gradient.h"
#undef RB_T
#undef RB_GRADIENT_FN
#undef RB_RECONSTRUCT_FN
#if defined(RB_POINT_LANES) && !defined(RB_FP64)
#define RB_T realv
#define RB_GRADIENT_FN rb_reconstruct_points_gradient
#define RB_RECONSTRUCT_FN rb_reconstruct_points
#include "gradient.h"
#undef RB_T
#undef RB_GRADIENT_FN
#undef RB_RECONSTRUCT_FN
#endif


#ifdef RB_TEXTURE
/* The device's own texture unit (issue 17; weights=texture): the samples as an image3d_t
 * (CL_R), read with linear filtering at unnormalised coordinates (sample i's centre at
 * i + 1/2), the zero edge as the border colour (0 in CL_R), the clamp edge as clamp-to-edge. Each axis's
 * taps become fetches as rb_fetch_pair pairs them: pair (2j, 2j + 1) of weight sum g one fetch
 * of weight g at first + 2j + w1 / g (for the tent the trilinear fetch, for the cubic B-spline
 * Sigg & Hadwiger's); a pair summing to 0 (the tent's derivative) two fetches at its samples;
 * a pair of zero weights none. The value of the cubic takes 8 fetches, each gradient
 * component 8 more; the tent's 1 and 2. */
/* One sampler, its addressing the edge mode the program is built for (-DRB_TEXTURE=edge + 1):
 * choosing between two samplers at run time crashes PoCL 3.1's compiler. */
#if RB_TEXTURE - 1 == RB_EDGE_CLAMP
__constant sampler_t rb_texture_sampler =
    CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_LINEAR;
#else
__constant sampler_t rb_texture_sampler =
    CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP | CLK_FILTER_LINEAR;
#endif

typedef struct {
    real w[RB_MAX_TAPS], at[RB_MAX_TAPS]; /* weight and position (lattice units) a fetch */
    int count;
} rb_axis_fetches;

/* The fetches of count tap weights w from lattice index first (into *out, not returned: a
 * returned struct is a noalias pointer, whose inlining Oclgrind 21.10 cannot run). */
RB_INLINE void rb_fetches(const real *w, int first, int count, rb_axis_fetches *out)
{
    rb_axis_fetches a;
    a.count = 0;
    for (int t = 0; t < count; t += 2) {
        real w0 = w[t], w1 = t + 1 < count ? w[t + 1] : 0, g = w0 + w1;
        if (g != 0) {
            a.w[a.count] = g;
            a.at[a.count++] = (real)(first + t) + w1 / g;
        } else if (w0 != 0) {
            a.w[a.count] = w0;
            a.at[a.count++] = (real)(first + t);
            a.w[a.count] = w1;
            a.at[a.count++] = (real)(first + t + 1);
        }
    }
    *out = a;
}

/* The sum of the fetches of three axes. */
RB_INLINE real rb_texture_sum(__read_only image3d_t s, const rb_axis_fetches *x,
                              const rb_axis_fetches *y, const rb_axis_fetches *z)
{
    real v = 0;
    for (int c = 0; c < z->count; c++)
        for (int b = 0; b < y->count; b++)
            for (int a = 0; a < x->count; a++) {
                float4 at = (float4)(x->at[a] + 0.5f, y->at[b] + 0.5f, z->at[c] + 0.5f, 0);
                v += x->w[a] * y->w[b] * z->w[c] * read_imagef(s, rb_texture_sampler, at).x;
            }
    return v;
}

/* Value and (unless grad is null) the exact gradient, lattice units, through the texture
 * unit: the derivative along an axis by the fetches of the derivative's weights. */
RB_INLINE real rb_reconstruct_texture(const rb_filter *f, __read_only image3d_t s, int nx,
                                      int ny, int nz, int edge, real ux, real uy, real uz,
                                      real *grad)
{
    real u[3] = {ux, uy, uz}, w[RB_MAX_TAPS], dw[RB_MAX_TAPS];
    int n[3] = {nx, ny, nz};
    rb_axis_fetches value[3], slope[3];
    for (int a = 0; a < 3; a++) {
        int first, count = rb_axis_span(f, &u[a], n[a], &first);
        for (int t = 0; t < count; t++) w[t] = rb_filter_weight(f, u[a] - (real)(first + t), &dw[t]);
        rb_fetches(w, first, count, &value[a]);
        rb_fetches(dw, first, count, &slope[a]);
    }
    (void)edge; /* the sampler's */
    if (grad) {
        grad[0] = rb_texture_sum(s, &slope[0], &value[1], &value[2]);
        grad[1] = rb_texture_sum(s, &value[0], &slope[1], &value[2]);
        grad[2] = rb_texture_sum(s, &value[0], &value[1], &slope[2]);
    }
    return rb_texture_sum(s, &value[0], &value[1], &value[2]);
}

/* What the probe and render kernels take as the samples, and how they reconstruct from them
 * (the gradient mode: exact only, rb_reconstruction_set_gradient refuses the others). */
#define RB_SAMPLES __read_only image3d_t
#define RB_RECONSTRUCT_AT(f, s, nx, ny, nz, edge, gradient, ux, uy, uz, grad)                    \
    rb_reconstruct_texture(f, s, nx, ny, nz, edge, ux, uy, uz, grad)
#else
#define RB_SAMPLES __global const rb_sample *
#define RB_RECONSTRUCT_AT rb_reconstruct_gradient
#endif

#endif
