/* Reconstruction by convolution of the samples with a catalogue filter (paper §2, §6.2):
 * value and exact gradient (convolution with the filter's derivative) at any point, shared
 * by the host reference and the kernels. Positions are in lattice index units (sample i of
 * an axis sits at u = i); gradients come back in the same units. */
#ifndef RB_RECONSTRUCT_H
#define RB_RECONSTRUCT_H

#include "filters.h"
#ifdef __OPENCL_C_VERSION__
#include "args.h"
#endif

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
 * support, half-open as the kernels' taps are: -radius <= u - k - center < radius (a tap at
 * -radius weighs what the profile gives there: 0, but the box's 1, rb_profile_pieces). A
 * position far outside is moved by a whole number of samples to just beyond the reach of the
 * lattice (*u is updated), which changes nothing in either edge mode and keeps indices small. Writes the first index and returns the count
 * (<= RB_MAX_TAPS). */
RB_INLINE int rb_axis_span(const rb_filter *f, real *u, int n, int *first)
{
    real radius = f->radius, lo = f->center - radius - 1, hi = n + f->center + radius;
    if (*u < lo || *u > hi) *u = floor(*u < lo ? lo : hi) + (*u - floor(*u));
    int k0 = (int)floor(*u - f->center - radius) + 1;
    int k1 = (int)floor(*u - f->center + radius);
    *first = k0;
    return RB_SPAN_COUNT(k1 - k0 + 1);
}

/* The sample of tap k on an axis of n samples: k clamped into the lattice. */
RB_INLINE int rb_clamp_index(int k, int n) { return k < 0 ? 0 : (k >= n ? n - 1 : k); }

/* Index of tap k on an axis of n samples, and whether its sample counts (zero edge mode
 * drops samples outside the lattice; clamp mode repeats the edge). */
RB_INLINE int rb_tap_index(int k, int n, int edge, real *keep)
{
    *keep = (edge == RB_EDGE_ZERO && (k < 0 || k >= n)) ? 0 : 1;
    return rb_clamp_index(k, n);
}

/* The lattice as the reconstruction reads it: the samples (x fastest), their count along each
 * axis and the edge mode; one argument where five travelled. (The texture path's samples are
 * an image3d_t, which no struct may hold: rb_reconstruct_texture takes them beside the
 * kernel's rb_lattice_arg.) */
typedef struct {
    const RB_GLOBAL rb_sample *s;
    int nx, ny, nz, edge;
} rb_grid;

#ifdef __OPENCL_C_VERSION__
/* The grid of a kernel's samples and lattice argument (through g, not returned: see
 * rb_fetches). */
RB_INLINE void rb_grid_of(rb_grid *g, const __global rb_sample *s, const rb_lattice_arg *l)
{
    g->s = s;
    g->nx = l->n.x;
    g->ny = l->n.y;
    g->nz = l->n.z;
    g->edge = l->edge;
}
#endif

/* One position's taps along an axis (rb_axis: first index, count, indices, weights and
 * derivatives) and the stage that normalises, pairs and masks them (rb_axis_stage), in kernels
 * for a row of up to RB_LANES taps. */
#ifdef RB_LANES
#define RB_AXIS_MAX RB_LANES
#else
#define RB_AXIS_MAX RB_MAX_TAPS
#endif
#define RB_T real
#define RB_TI int
#define RB_AXIS rb_axis
#define RB_FETCH_PAIR rb_fetch_pair
#define RB_AXIS_CLAMP rb_axis_clamp
#define RB_AXIS_EDGE rb_axis_edge
#define RB_AXIS_STAGE rb_axis_stage
#define RB_CLAMP_INDEX rb_clamp_index
#include "axis.h"

/* The taps of position u on an axis of n samples weighed by the family's profile, normalised
 * (by S where by sum: rb_filter_weight): the host's reference, and the texture path's. */
RB_INLINE void rb_axis_taps(const rb_filter *f, real u, int n, int edge, rb_axis *a)
{
    a->count = rb_axis_span(f, &u, n, &a->first);
    for (int t = 0; t < a->count; t++)
        a->w[t] = rb_filter_weight(f, u - (real)(a->first + t), &a->dw[t]);
    rb_axis_stage(f, 0, n, edge, a);
    rb_axis_clamp(a, n);
}

/* Kernels built for a family with tap polynomials (RB_TAP_POLY, rb_filter_tap_table) weigh
 * each tap by its polynomial of the position's fraction: a piecewise polynomial's best-known
 * form (each weight once per axis, Horner's rule, no pieces to select), unless built with
 * RB_GENERAL_WEIGHTS (the `-general` jobs, which measure what it saves) to take the profile
 * at every tap. */
#if defined(RB_TAP_POLY) && !defined(RB_GENERAL_WEIGHTS)
#define RB_TAP_FORM
#endif
/* So too a family whose table is rows of taps by fraction (RB_TAP_ROWS, the pass-band designs):
 * the points-as-lanes kernels take each axis's row once (rb_tap_rows). */
#if defined(RB_TAP_ROWS) && !defined(RB_GENERAL_WEIGHTS)
#define RB_ROWS_FORM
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

/* The x row of taps x0 .. x0 + RB_LANES - 1 at lattice row (y, z), under the grid's edge
 * mode; inside (a constant at every call, so that it folds): the row is known to lie inside
 * the lattice. */
RB_INLINE realv rb_lattice_row(const rb_grid *g, int x0, int y, int z, int inside)
{
#ifndef RB_NO_LOADS
    if (inside)
        return RB_DECODE_V(RB_TO_REALV(RB_VLOAD(0, g->s + ((long)z * g->ny + y) * g->nx + x0)));
#else
    (void)inside; /* no loads: every row the same way */
#endif
    real ky, kz;
    int iy = rb_tap_index(y, g->ny, g->edge, &ky), iz = rb_tap_index(z, g->nz, g->edge, &kz);
    return rb_row(g->s + ((long)iz * g->ny + iy) * g->nx, x0, g->nx, g->edge) * (kz * ky);
}

/* Whether the rows x0 .. x0 + RB_LANES - 1 at y0 .., z0 .. (RB_TAPS each) all lie inside
 * the lattice: the common case, whose sums then run without edge handling. The callers call
 * their sum once with inside = 1 and once with 0, so that each copy folds. */
RB_INLINE int rb_taps_inside(const rb_grid *g, int x0, int y0, int z0)
{
    return x0 >= 0 && x0 + RB_LANES <= g->nx && y0 >= 0 && y0 + RB_TAPS <= g->ny && z0 >= 0 &&
           z0 + RB_TAPS <= g->nz;
}

/* The grid whose rows the separable sums read: the zero edge is in their weights
 * (rb_axis_stage), so the rows only clamp. */
RB_INLINE void rb_clamped_rows(const rb_grid *g, rb_grid *rows)
{
    *rows = *g;
    rows->edge = RB_EDGE_CLAMP;
}

/* The rows of taps, summed. */
RB_INLINE real rb_rows_sum(const rb_grid *g, int inside, int x0, int y0, int z0)
{
    realv sum = 0;
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++) sum += rb_lattice_row(g, x0, y0 + b, z0 + c, inside);
    return rb_lane_sum(sum);
}

/* The loads-only bound kernel (issue 8): every row the reconstruction reads, at the same
 * addresses, only summed (spherical filters: every row of the cube, the ball's a subset; the
 * rows clamped, as the separable sums read them: a mask is arithmetic, not a load). */
RB_INLINE real rb_reconstruct_loads(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                    real uz)
{
    int x0, y0, z0;
    rb_axis_span(f, &ux, g->nx, &x0);
    rb_axis_span(f, &uy, g->ny, &y0);
    rb_axis_span(f, &uz, g->nz, &z0);
    rb_grid rows;
    rb_clamped_rows(g, &rows);
    if (rb_taps_inside(g, x0, y0, z0)) return rb_rows_sum(&rows, 1, x0, y0, z0);
    return rb_rows_sum(&rows, 0, x0, y0, z0);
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

/* The taps of position u on an axis of n samples, one position's in the kernels: a row of
 * RB_LANES weights (and derivatives) at once, from the tap polynomials or the profile, then
 * the stage (the lanes beyond RB_TAPS keep the source's 0) but for the edge, which the caller
 * applies (rb_axis_edge) only where a tap may lie outside. No clamped indices: the rows load
 * from first. */
RB_INLINE void rb_axis_row(const rb_filter *f, real u, int n, rb_axis *a)
{
    a->count = rb_axis_span(f, &u, n, &a->first);
    realv dw;
#ifdef RB_TAP_FORM
    realv w = rb_tap_row(f, RB_TAP_PHASE(f, u, (real)a->first), &dw);
#else
    realv w = rb_filter_weights(f, u - ((real)a->first + RB_LANE_IDS), &dw);
#endif
    RB_VSTORE(w, 0, a->w);
    RB_VSTORE(dw, 0, a->dw);
    rb_axis_stage(f, 1, n, RB_EDGE_CLAMP, a);
}

/* Separable sum: per x lane, the samples weighted along y and z (and by their
 * derivatives), then along x. */
RB_INLINE real rb_separable_sum(const rb_grid *rows, int inside, const rb_axis *x,
                                const rb_axis *y, const rb_axis *z, real *grad)
{
    realv acc = 0, acc_dy = 0, acc_dz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        for (int b = 0; b < RB_TAPS; b++) {
            realv row = rb_lattice_row(rows, x->first, y->first + b, z->first + c, inside);
            acc += (z->w[c] * y->w[b]) * row;
            acc_dy += (z->w[c] * y->dw[b]) * row;
            acc_dz += (z->dw[c] * y->w[b]) * row;
        }
    }
    realv wx = RB_VLOAD(0, x->w);
    if (grad) {
        grad[0] = rb_lane_sum(RB_VLOAD(0, x->dw) * acc);
        grad[1] = rb_lane_sum(wx * acc_dy);
        grad[2] = rb_lane_sum(wx * acc_dz);
    }
    return rb_lane_sum(wx * acc);
}

RB_INLINE real rb_reconstruct_separable(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                        real uz, real *grad)
{
    rb_axis x, y, z;
    rb_axis_row(f, ux, g->nx, &x);
    rb_axis_row(f, uy, g->ny, &y);
    rb_axis_row(f, uz, g->nz, &z);
    rb_grid rows;
    rb_clamped_rows(g, &rows);
    if (rb_taps_inside(g, x.first, y.first, z.first))
        return rb_separable_sum(&rows, 1, &x, &y, &z, grad);
    rb_axis_edge(g->nx, g->edge, &x);
    rb_axis_edge(g->ny, g->edge, &y);
    rb_axis_edge(g->nz, g->edge, &z);
    return rb_separable_sum(&rows, 0, &x, &y, &z, grad);
}

/* Spherical sum over the rows of taps that reach the ball, from the first taps k0 at the
 * positions u (rb_axis_span's). */
RB_INLINE real rb_spherical_sum(const rb_filter *f, const rb_grid *g, int inside, const int *k0,
                                const real *u, real *grad)
{
    realv ex = u[0] - ((real)k0[0] + RB_LANE_IDS), ex2 = ex * ex;
    realv v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        real ez = u[2] - (real)(k0[2] + c);
        for (int b = 0; b < RB_TAPS; b++) {
            real ey = u[1] - (real)(k0[1] + b), eyz2 = ey * ey + ez * ez;
            if (eyz2 >= f->radius * f->radius) continue; /* the row misses the ball */
            realv sample = rb_lattice_row(g, k0[0], k0[1] + b, k0[2] + c, inside);
            /* beyond the radius the profile is 0 */
            realv r = sqrt(ex2 + eyz2), dw;
            v += rb_filter_weights(f, r, &dw) * sample;
            realv gr = r > 0 ? dw * sample / r : 0;
            gx += gr * ex;
            gy += gr * ey;
            gz += gr * ez;
        }
    }
    if (grad) {
        grad[0] = rb_lane_sum(gx);
        grad[1] = rb_lane_sum(gy);
        grad[2] = rb_lane_sum(gz);
    }
    return rb_lane_sum(v);
}

RB_INLINE real rb_reconstruct_spherical(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                        real uz, real *grad)
{
    real u[3] = {ux, uy, uz};
    int k0[3];
    rb_axis_span(f, &u[0], g->nx, &k0[0]);
    rb_axis_span(f, &u[1], g->ny, &k0[1]);
    rb_axis_span(f, &u[2], g->nz, &k0[2]);
    if (rb_taps_inside(g, k0[0], k0[1], k0[2])) return rb_spherical_sum(f, g, 1, k0, u, grad);
    return rb_spherical_sum(f, g, 0, k0, u, grad);
}
#else
/* Separable filter: sum over the per-axis taps, 4 + 4 + 4 weight evaluations for a cubic
 * rather than 64; each x row's sums weighted by z's and y's weights together (the kernels'
 * points as lanes weigh by y, then by z: another rounding, so a form of its own). */
RB_INLINE real rb_reconstruct_separable(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                        real uz, real *grad)
{
    real v = 0, gx = 0, gy = 0, gz = 0;
    rb_axis x, y, z;
    rb_axis_taps(f, ux, g->nx, g->edge, &x);
    rb_axis_taps(f, uy, g->ny, g->edge, &y);
    rb_axis_taps(f, uz, g->nz, g->edge, &z);
    for (int c = 0; c < z.count; c++) {
        for (int b = 0; b < y.count; b++) {
            const RB_GLOBAL rb_sample *row = g->s + ((long)z.index[c] * g->ny + y.index[b]) * g->nx;
            real sx = 0, dsx = 0;
            for (int a = 0; a < x.count; a++) {
                real sample = row[x.index[a]];
                sx += x.w[a] * sample;
                dsx += x.dw[a] * sample;
            }
            v += z.w[c] * y.w[b] * sx;
            gx += z.w[c] * y.w[b] * dsx;
            gy += z.w[c] * y.dw[b] * sx;
            gz += z.dw[c] * y.w[b] * sx;
        }
    }
    if (grad) { grad[0] = gx; grad[1] = gy; grad[2] = gz; }
    return v;
}

/* Spherical filter: every sample of the (2r)^3 neighbourhood within distance r. */
RB_INLINE real rb_reconstruct_spherical(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                        real uz, real *grad)
{
    int x0, y0, z0;
    int cx = rb_axis_span(f, &ux, g->nx, &x0);
    int cy = rb_axis_span(f, &uy, g->ny, &y0);
    int cz = rb_axis_span(f, &uz, g->nz, &z0);
    real r2max = f->radius * f->radius;
    real v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < cz; c++) {
        real kz, ez = uz - (real)(z0 + c);
        int iz = rb_tap_index(z0 + c, g->nz, g->edge, &kz);
        for (int b = 0; b < cy; b++) {
            real ky, ey = uy - (real)(y0 + b);
            int iy = rb_tap_index(y0 + b, g->ny, g->edge, &ky);
            for (int a = 0; a < cx; a++) {
                real kx, ex = ux - (real)(x0 + a);
                int ix = rb_tap_index(x0 + a, g->nx, g->edge, &kx);
                real r2 = ex * ex + ey * ey + ez * ez;
                if (r2 >= r2max) continue;
                real r = sqrt(r2), dw;
                real sample = kx * ky * kz * g->s[((long)iz * g->ny + iy) * g->nx + ix];
                v += rb_filter_weight(f, r, &dw) * sample;
                /* grad of h_r(|e|) is h_r'(r) e / r; zero at the centre (h_r'(0) = 0) */
                real gr = r > 0 ? dw * sample / r : 0;
                gx += gr * ex; gy += gr * ey; gz += gr * ez;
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

/* The taps of sixteen points along an axis (rb_point_axis) and their stage; the indices
 * clamped by min and max, not clamp(intv, int, int): Oclgrind 21.10 gets that one wrong. */
#define RB_AXIS_MAX RB_TAPS
#define RB_T realv
#define RB_TI intv
#define RB_AXIS rb_point_axis
#define RB_FETCH_PAIR rb_point_fetch_pair
#define RB_AXIS_CLAMP rb_point_clamp
#define RB_AXIS_EDGE rb_point_edge
#define RB_AXIS_STAGE rb_point_stage
#ifdef RB_PADDED /* the samples inside a border of RB_PADDED that holds the edge mode's */
#define RB_CLAMP_INDEX(k, n) ((void)(n), (k) + RB_PADDED) /* (probe.c: padded): nothing to clamp */
#else
#define RB_CLAMP_INDEX(k, n) min(max(k, (intv)0), (intv)((n) - 1))
#endif
#include "axis.h"

/* The first lattice index whose sample reaches each lane's u along one axis, u moved as
 * rb_axis_span moves it (*u updated), and the taps' indices from it. */
RB_INLINE void rb_point_span(const rb_filter *f, realv *u, int n, rb_point_axis *a)
{
    real radius = f->radius, lo = f->center - radius - 1, hi = n + f->center + radius;
    realv fraction = *u - floor(*u);
    *u = *u < lo ? floor(lo) + fraction : (*u > hi ? floor(hi) + fraction : *u);
    a->first = convert_int16(floor(*u - f->center - radius)) + 1;
    a->count = RB_TAPS;
    rb_point_clamp(a, n);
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

#ifdef RB_ROWS_FORM
/* Entries at[p] + offset of the filter's table for sixteen points. */
RB_INLINE realv rb_table_gather(RB_CONSTANT const real *table, const int *at, int offset)
{
    RB_CONSTANT const real *t = table + offset;
    return (realv)(t[at[0]], t[at[1]], t[at[2]], t[at[3]], t[at[4]], t[at[5]], t[at[6]], t[at[7]],
                   t[at[8]], t[at[9]], t[at[10]], t[at[11]], t[at[12]], t[at[13]], t[at[14]],
                   t[at[15]]);
}

/* The taps of sixteen points from a table of rows of taps (the pass-band design of
 * rb_profile_passband: row j the n taps at fraction j / rows, then the rows' slopes): the
 * row and the offset within it once an axis, not at every tap, then two loads a tap and point.
 * The same numbers as the profile's at each tap: tap t's fraction is the position's, its
 * column t (the support's first tap is first), within the table. */
RB_INLINE void rb_tap_rows(const rb_filter *f, realv u, rb_point_axis *a)
{
    int n = (int)f->p[0];
    real rows = f->p[2];
    realv x = u - convert_float16(a->first), pos = (x - floor(x)) * rows, row = floor(pos);
    realv along = pos - row;
    int at[16];
    vstore16(convert_int16(fmin(row, rows - 1)) * n, 0, at);
    for (int t = 0; t < RB_TAPS; t++) {
        realv w = rb_table_gather(f->table, at, t);
        realv slope = rb_table_gather(f->table, at, t + ((int)rows + 1) * n);
        a->dw[t] = f->norm * slope;
        a->w[t] = f->norm * (w + along / rows * slope);
    }
}
#endif

/* The taps of sixteen points along an axis of n samples: tap t's weight for every point from
 * its polynomial or the profile, then the stage. */
RB_INLINE void rb_point_taps(const rb_filter *f, realv u, int n, int edge, rb_point_axis *a)
{
    rb_point_span(f, &u, n, a);
#ifdef RB_TAP_FORM
    realv phi = RB_TAP_PHASE(f, u, convert_float16(a->first));
#endif
#ifdef RB_ROWS_FORM
    rb_tap_rows(f, u, a);
#else
    for (int t = 0; t < RB_TAPS; t++) {
#ifdef RB_TAP_FORM
        a->w[t] = rb_tap_points(f, t, phi, &a->dw[t]);
#else
        a->w[t] = rb_filter_weights(f, u - convert_float16(a->first + t), &a->dw[t]);
#endif
    }
#endif
#ifdef RB_PADDED
    edge = RB_EDGE_CLAMP; /* the border holds the zero edge's zeros */
#endif
    rb_point_stage(f, 1, n, edge, a);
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

#ifdef RB_PADDED
/* A point's x row of taps as one vector of RB_ROW lanes >= RB_TAPS (rb_points_value_rows). */
#if RB_TAPS <= 4
#define RB_ROW 4
#elif RB_TAPS <= 8
#define RB_ROW 8
#else
#define RB_ROW 16
#endif
typedef RB_PASTE(float, RB_ROW) rb_rowv;
#ifdef RB_NO_LOADS /* the arithmetic-only bound: numbers made from the addresses */
#define RB_ROW_AT(s, i) ((rb_rowv)(float)(i))
#else
#define RB_ROW_AT(s, i) RB_PASTE(vload, RB_ROW)(0, (s) + (i))
#endif

/* The value of sixteen points on padded samples, as a C loop over the points has it: each x
 * row of a point's taps one load (at its first sample at[p] plus an offset the same for all
 * sixteen), the rows summed along y for each z (independent sums: no one chain of FMAs),
 * those along z, then the row along x (only the RB_TAPS lanes: those beyond read samples past
 * the taps). A load a row, not a gather a tap; x summed last, not first as in
 * rb_reconstruct_points, so the last bits differ. */
RB_INLINE realv rb_points_value_rows(const rb_grid *g, const rb_point_axis *x,
                                     const rb_point_axis *y, const rb_point_axis *z,
                                     const int *at)
{
    const int px = g->nx + 2 * RB_PADDED, py = g->ny + 2 * RB_PADDED;
    float w[3][RB_TAPS][16], v[16]; /* tap t's weight of point p along x, y, z */
    for (int t = 0; t < RB_TAPS; t++)
        vstore16(x->w[t], 0, w[0][t]), vstore16(y->w[t], 0, w[1][t]), vstore16(z->w[t], 0, w[2][t]);
    for (int p = 0; p < 16; p++) {
        rb_rowv acc = 0;
#pragma unroll
        for (int c = 0; c < RB_TAPS; c++) {
            rb_rowv along_y = 0;
#pragma unroll
            for (int b = 0; b < RB_TAPS; b++)
                along_y += w[1][b][p] * RB_ROW_AT(g->s, at[p] + (c * py + b) * px);
            acc += w[2][c][p] * along_y;
        }
        float row[RB_ROW], sum = 0;
        RB_PASTE(vstore, RB_ROW)(acc, 0, row);
#pragma unroll
        for (int a = 0; a < RB_TAPS; a++) sum += w[0][a][p] * row[a];
        v[p] = sum;
    }
    return vload16(0, v);
}
#endif

/* Value (and gradient, lattice units, unless grad is null) of sixteen points: the samples
 * weighted along x, then y, then z, each stage carrying the derivatives taken so far. */
RB_INLINE realv rb_reconstruct_points(const rb_filter *f, const rb_grid *g, realv ux, realv uy,
                                      realv uz, realv *grad)
{
    rb_point_axis x, y, z;
    rb_point_taps(f, ux, g->nx, g->edge, &x);
    rb_point_taps(f, uy, g->ny, g->edge, &y);
    rb_point_taps(f, uz, g->nz, g->edge, &z);
#ifdef RB_PADDED /* rb_gather_at */
    const int px = g->nx + 2 * RB_PADDED, py = g->ny + 2 * RB_PADDED;
    int at[16];
    vstore16((z.index[0] * py + y.index[0]) * px + x.index[0], 0, at);
    if (!grad) return rb_points_value_rows(g, &x, &y, &z, at);
#endif
    realv v = 0, gx = 0, gy = 0, gz = 0;
    for (int c = 0; c < RB_TAPS; c++) {
        realv vy = 0, dxy = 0, dyy = 0;
        for (int b = 0; b < RB_TAPS; b++) {
#ifndef RB_PADDED
            intv row = (z.index[c] * g->ny + y.index[b]) * g->nx;
#endif
            realv sx = 0, dsx = 0;
            for (int a = 0; a < RB_TAPS; a++) {
#ifdef RB_PADDED
                realv sample = rb_gather_at(g->s, at, (c * py + b) * px + a);
#else
                realv sample = rb_gather(g->s, row + x.index[a]);
#endif
                sx += x.w[a] * sample;
                if (grad) dsx += x.dw[a] * sample;
            }
            vy += y.w[b] * sx;
            if (grad) dxy += y.w[b] * dsx, dyy += y.dw[b] * sx;
        }
        v += z.w[c] * vy;
        if (grad) gx += z.w[c] * dxy, gy += z.w[c] * dyy, gz += z.dw[c] * vy;
    }
    if (grad) grad[0] = gx, grad[1] = gy, grad[2] = gz;
    return v;
}

#if defined(RB_PADDED) && defined(RB_LOADS_ROWS)
/* The loads of rb_points_value_rows alone (probe-value-loads): every x row of each point's
 * taps one vector load, summed. */
RB_INLINE realv rb_points_row_loads(const rb_grid *g, const int *at)
{
    const int px = g->nx + 2 * RB_PADDED, py = g->ny + 2 * RB_PADDED;
    float v[16];
    for (int p = 0; p < 16; p++) {
        rb_rowv acc = 0;
#pragma unroll
        for (int c = 0; c < RB_TAPS; c++)
#pragma unroll
            for (int b = 0; b < RB_TAPS; b++) acc += RB_ROW_AT(g->s, at[p] + (c * py + b) * px);
        float row[RB_ROW], sum = 0;
        RB_PASTE(vstore, RB_ROW)(acc, 0, row);
        for (int a = 0; a < RB_TAPS; a++) sum += row[a];
        v[p] = sum;
    }
    return vload16(0, v);
}
#endif

/* The loads-only bound kernel of it: the same gathers, only summed (built with RB_LOADS_ROWS:
 * the value's row loads, rb_points_row_loads). */
RB_INLINE realv rb_reconstruct_points_loads(const rb_filter *f, const rb_grid *g, realv ux,
                                            realv uy, realv uz)
{
    rb_point_axis x, y, z;
    rb_point_span(f, &ux, g->nx, &x);
    rb_point_span(f, &uy, g->ny, &y);
    rb_point_span(f, &uz, g->nz, &z);
    realv sum = 0;
#ifdef RB_PADDED
    const int px = g->nx + 2 * RB_PADDED, py = g->ny + 2 * RB_PADDED;
    int at[16];
    vstore16((z.index[0] * py + y.index[0]) * px + x.index[0], 0, at);
#ifdef RB_LOADS_ROWS
    return (void)sum, rb_points_row_loads(g, at);
#endif
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++)
            for (int a = 0; a < RB_TAPS; a++) sum += rb_gather_at(g->s, at, (c * py + b) * px + a);
#else
    for (int c = 0; c < RB_TAPS; c++)
        for (int b = 0; b < RB_TAPS; b++)
            for (int a = 0; a < RB_TAPS; a++)
                sum += rb_gather(g->s, (z.index[c] * g->ny + y.index[b]) * g->nx + x.index[a]);
#endif
    return sum;
}
#endif

/* A lattice filter (RB_BOX, issue 28): over each coset of its lattice, a CC grid of the
 * volume's spacing shifted by the coset's offset and stored after the one before, every sample
 * within the weight's reach (its radius along each axis, half-open as rb_axis_span's) weighed
 * by the 3D weight at its offset from the position; one point at a time, in both dialects. */
RB_INLINE real rb_reconstruct_box(const rb_filter *f, const rb_grid *g, real ux, real uy,
                                  real uz, real *grad)
{
    int kind = rb_family_lattice(f->family), n[3] = {g->nx, g->ny, g->nz};
    long grid = (long)g->nx * g->ny * g->nz;
    real v = 0, gs[3] = {0, 0, 0};
    for (int c = 0; c < rb_lattice_cosets(kind); c++) {
        real e[3] = {ux - rb_coset_offset(kind, c, 0), uy - rb_coset_offset(kind, c, 1),
                     uz - rb_coset_offset(kind, c, 2)};
        int k0[3], count[3];
        for (int a = 0; a < 3; a++) count[a] = rb_axis_span(f, &e[a], n[a], &k0[a]);
        const RB_GLOBAL rb_sample *coset = g->s + c * grid;
        for (int k = 0; k < count[2]; k++) {
            real kz;
            int iz = rb_tap_index(k0[2] + k, g->nz, g->edge, &kz);
            for (int j = 0; j < count[1]; j++) {
                real ky;
                int iy = rb_tap_index(k0[1] + j, g->ny, g->edge, &ky);
                for (int i = 0; i < count[0]; i++) {
                    real kx, dw[3];
                    int ix = rb_tap_index(k0[0] + i, g->nx, g->edge, &kx);
                    real w = rb_box_weight(f, e[0] - (k0[0] + i), e[1] - (k0[1] + j),
                                           e[2] - (k0[2] + k), grad ? dw : 0);
                    long at = ((long)iz * g->ny + iy) * g->nx + ix;
                    real sample = kx * ky * kz * (real)RB_DECODE(coset[at]);
                    v += w * sample;
                    for (int a = 0; grad && a < 3; a++) gs[a] += dw[a] * sample;
                }
            }
        }
    }
    if (grad) grad[0] = gs[0], grad[1] = gs[1], grad[2] = gs[2];
    return v;
}

/* Value of the reconstruction at lattice position (ux, uy, uz); its gradient into grad
 * (lattice units) unless grad is null. */
RB_INLINE real rb_reconstruct(const rb_filter *f, const rb_grid *g, real ux, real uy, real uz,
                              real *grad)
{
    if (rb_family_symmetry(f->family) == RB_SPHERICAL)
        return rb_reconstruct_spherical(f, g, ux, uy, uz, grad);
    if (rb_family_symmetry(f->family) == RB_BOX) return rb_reconstruct_box(f, g, ux, uy, uz, grad);
    return rb_reconstruct_separable(f, g, ux, uy, uz, grad);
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
 * unit: the derivative along an axis by the fetches of the derivative's weights; the taps by
 * the profile (rb_axis_taps), the edge the sampler's (no masks: fetches pair the filter's
 * weights). */
RB_INLINE real rb_reconstruct_texture(const rb_filter *f, __read_only image3d_t s,
                                      const rb_lattice_arg *l, real ux, real uy, real uz,
                                      real *grad)
{
    real u[3] = {ux, uy, uz};
    int n[3] = {l->n.x, l->n.y, l->n.z};
    rb_axis_fetches value[3], slope[3];
    for (int a = 0; a < 3; a++) {
        rb_axis taps;
        rb_axis_taps(f, u[a], n[a], RB_EDGE_CLAMP, &taps);
        rb_fetches(taps.w, taps.first, taps.count, &value[a]);
        rb_fetches(taps.dw, taps.first, taps.count, &slope[a]);
    }
    if (grad) {
        grad[0] = rb_texture_sum(s, &slope[0], &value[1], &value[2]);
        grad[1] = rb_texture_sum(s, &value[0], &slope[1], &value[2]);
        grad[2] = rb_texture_sum(s, &value[0], &value[1], &slope[2]);
    }
    return rb_texture_sum(s, &value[0], &value[1], &value[2]);
}

/* What the probe and render kernels take as the samples, and how they reconstruct from them
 * and the lattice argument (the gradient mode: exact only, rb_reconstruction_set_gradient
 * refuses the others). */
#define RB_SAMPLES __read_only image3d_t
#define RB_RECONSTRUCT_AT rb_reconstruct_texture
#elif defined(__OPENCL_C_VERSION__)
#define RB_SAMPLES __global const rb_sample *
/* The reconstruction of a kernel's samples on its lattice argument, by the gradient mode. */
RB_INLINE real rb_reconstruct_at(const rb_filter *f, RB_SAMPLES s, const rb_lattice_arg *l,
                                 real ux, real uy, real uz, real *grad)
{
    rb_grid g;
    rb_grid_of(&g, s, l);
    return rb_reconstruct_gradient(f, &g, l->gradient, ux, uy, uz, grad);
}
#define RB_RECONSTRUCT_AT rb_reconstruct_at
#endif

#endif
