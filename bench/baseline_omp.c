/* The OpenMP baselines (issue 8, issue 15, issue 27, SPEC §11), timed in the rounds of
 * `reconbench time --baseline` (protocol: src/study/baseline.h) on the same seeded points of the
 * same ml volume as the kernels; gcc -O3 -march=native -fopenmp, all cores, wall clock per run.
 *
 *   openmp        the straightforward loop: the shared host reconstruction (kernels/
 *                 reconstruct.h, double, any filter) over the points, `omp parallel for`;
 *   openmp-float  the like-for-like loop a C programmer who cared would ship, for every
 *                 separable family: float; one axis-weight function per family (the table
 *                 `loops` below) gives the weights and derivatives of an axis's N = ceil(2r)
 *                 taps at once, in the family's best-known form —
 *                   the piecewise polynomials (tent, BC cubics, B-splines of degree 0 to 7,
 *                   o-MOMS, spline16/36/64): each tap's weight the polynomial of the fraction
 *                   it is on its cell (fitted once to the double profile at degree + 1 nodes,
 *                   so exact), inlined into the loop;
 *                   the cosine bell, the cosine-windowed sinc and the sinc's cosine and Lanczos
 *                   windows: cos and sin of k (y - d) at each tap by angle addition from one
 *                   sine and cosine of k y an axis; the sinc from sin(pi (y - d)) = ±sin(pi y);
 *                   the Gaussian: exp(-y^2/2s^2) and exp(|y|/2s^2), two exps an axis, and the
 *                   other taps by the ratio recurrence; the Kaiser window: I0's series by
 *                   Horner's rule, cut where its terms fall below float's digits for the
 *                   filter's alpha; Welch: 1 - u^2; pass-band: one row of the design's table
 *                   and its slopes an axis;
 *                 a filter normalised by sum divides the taps by their sum (the derivatives by
 *                 the quotient rule), the others take the constant; then the separable
 *                 contraction x, y, z of the N^3 samples (a prefiltered filter's coefficients,
 *                 made as the double loop makes them), specialised to N so that it unrolls,
 *                 over a zero border so that no tap is tested, and `omp parallel for simd`
 *                 across points. The value-only job computes no derivative. It declines the
 *                 spherical families and the texture unit's weights (weights=8bit, texture).
 *
 * Each prepared openmp-float job is checked against the double reconstruction at its first 4096
 * points, at the lattice positions the float loop computes from its float coordinates (each
 * within 2e-4 of a sample of the exact one): values and gradients within 2e-4 of
 * max(1, |double|). A filter that float cannot hold to that (a sinc of many cycles a sample)
 * is declined, with the difference. */
#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/passband.h"
#include "jobs/probe.h"
#include "jobs/reconstruction.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_JOBS 64
#define CHECK_POINTS 4096
#define TOLERANCE 2e-4
#define MAX_TAPS 15   /* ceil(2r) for r <= RB_MAX_RADIUS, and the widest pass-band design */
#define MAX_DEGREE 7  /* of the polynomial families (the B-spline of degree 7) */
#define SERIES_TERMS 32 /* of the Kaiser window's series at most (RB_KAISER_TERMS) */

typedef struct fast_lattice fast_lattice;
/* An axis's weights w[t] and derivatives dw[t] at fraction g (below), or its weights alone. */
typedef void axis_fn(const fast_lattice *l, float g, float *w, float *dw);

/* The float loop's filter and lattice. Along an axis at lattice position u the taps are
 * floor(u - start) + 1 + t, t = 0 .. n - 1, where g is the fraction of u - start (the lattice's
 * origin is moved by start, so that the point's coordinate gives u - start at once); tap t lies
 * at distance x_t = y - d[t] from the point, y = g + y0 in [-1, 1), d[center] = 0. */
struct fast_lattice {
    int n, degree; /* taps an axis; the polynomials' degree, or -1: weights does the axis */
    axis_fn *const *weights; /* {weights alone, with derivatives} */
    double start;
    float y0, radius, norm;
    int by_sum, center, half_turns;
    float d[MAX_TAPS];
    float poly[MAX_TAPS][MAX_DEGREE + 1]; /* tap t's polynomial in g, c_0 first */
    /* angle addition: the rates k, and cos k d, sin k d of every tap */
    float k[2], cos_kd[2][MAX_TAPS], sin_kd[2][MAX_TAPS];
    float window[4]; /* a cosine window's polynomial in cos(omega u), b_0 first */
    int terms;       /* Kaiser: of the series; pass-band: the design's rows (offsets) */
    float series[2][SERIES_TERMS]; /* Kaiser: I0 / I0(alpha), alpha^2 I1(z) / (z I0(alpha)) in q */
    float kaiser_q;  /* alpha^2 / 4 */
    float gauss_a, gauss_h, gauss_q[MAX_TAPS]; /* 1/(2 s^2), exp(-a), exp(-2 m a) */
    float *rows;     /* pass-band: the design's rows of weights, then of slopes (times norm) */
    int pad, m[3];
    float *padded;
    float origin[3], inv_spacing[3];
};

/* A filter normalised by sum divides by the sum of its taps (and the derivatives by the
 * quotient rule); the others multiply by the constant. */
static inline void normalise(const fast_lattice *l, float *w, float *dw, int derivatives)
{
    float scale = l->norm, dsum = 0;
    if (l->by_sum) {
        float sum = 0;
        for (int t = 0; t < l->n; t++) sum += w[t], dsum += derivatives ? dw[t] : 0;
        scale = 1 / sum;
    }
    for (int t = 0; t < l->n; t++) {
        w[t] *= scale;
        if (derivatives) dw[t] = (dw[t] - w[t] * dsum) * scale; /* dsum 0 but by sum */
    }
}

/* cos k(y - d[t]) and, into *s, sin k(y - d[t]) from cos k y and sin k y: angle addition. */
static inline float turn(const fast_lattice *l, int i, int t, float cy, float sy, float *s)
{
    *s = sy * l->cos_kd[i][t] - cy * l->sin_kd[i][t];
    return cy * l->cos_kd[i][t] + sy * l->sin_kd[i][t];
}

/* sin(u)/u and its derivative from sin u and cos u; below 1 the series, as kernels/profiles.h
 * takes it in float. */
static inline float sinc_of(float u, float s, float c, float *d)
{
    float u2 = u * u;
    int near = fabsf(u) < 1;
    *d = near ? u * (-1.0f / 3 + u2 * (1.0f / 30 - u2 * (1.0f / 840 - u2 / 45360))) : (u * c - s) / u2;
    return near ? 1 - u2 / 6 * (1 - u2 / 20 * (1 - u2 / 42 * (1 - u2 / 72))) : s / u;
}

/* The piecewise polynomials: tap t's weight by Horner's rule in g, its derivative alongside;
 * the tent's 1 - g and g (its fit, checked). */
static inline void poly_weights(const fast_lattice *l, int n, int degree, float g, float *w,
                                float *dw, int derivatives)
{
    if (n == 2 && degree == 1) {
        w[0] = 1 - g, w[1] = g, dw[0] = -1, dw[1] = 1;
        return;
    }
    for (int t = 0; t < n; t++) {
        const float *c = l->poly[t];
        float v = c[degree], d = degree ? v : 0;
        if (degree) v = v * g + c[degree - 1];
        for (int k = degree - 2; k >= 0; k--) {
            if (derivatives) d = d * g + v;
            v = v * g + c[k];
        }
        w[t] = v;
        if (derivatives) dw[t] = d;
    }
}

/* The truncated Gaussian: the centre tap's exp(-a y^2), and the ratio to the next tap outward,
 * exp((2(y - m) - 1) a) to the right (the other side's with -y), from p = exp(a |y|) and the
 * constants exp(-a), exp(-2 m a): nothing above e^a on the way (e^50 at s = 0.1, the least). */
static inline void gauss_weights(const fast_lattice *l, float g, float *w, float *dw,
                                 int derivatives)
{
    float y = g + l->y0, a = l->gauss_a, p = expf(a * fabsf(y));
    float grow = p * l->gauss_h * p, shrink = l->gauss_h / p / p; /* exp((+-2|y| - 1) a) */
    float right = y >= 0 ? grow : shrink, left = y >= 0 ? shrink : grow;
    int c = l->center;
    w[c] = expf(-a * y * y);
    for (int t = c + 1; t < l->n; t++) w[t] = w[t - 1] * right * l->gauss_q[t - c - 1];
    for (int t = c - 1; t >= 0; t--) w[t] = w[t + 1] * left * l->gauss_q[c - t - 1];
    for (int t = 0; t < l->n; t++) {
        float x = y - l->d[t];
        w[t] = fabsf(x) < l->radius ? w[t] : 0;
        if (derivatives) dw[t] = -2 * a * x * w[t];
    }
    normalise(l, w, dw, derivatives);
}

/* The cosine bell 1 + cos(k x), k = pi / r. */
static inline void cosbell_weights(const fast_lattice *l, float g, float *w, float *dw,
                                   int derivatives)
{
    float y = g + l->y0, cy = cosf(l->k[0] * y), sy = sinf(l->k[0] * y);
    for (int t = 0; t < l->n; t++) {
        float s, c = turn(l, 0, t, cy, sy, &s);
        int in = fabsf(y - l->d[t]) < l->radius;
        w[t] = in ? 1 + c : 0;
        if (derivatives) dw[t] = in ? -l->k[0] * s : 0;
    }
    normalise(l, w, dw, derivatives);
}

/* The cosine-windowed sinc (1 + cos(k0 x)) sinc(k1 x), k0 = pi / r, k1 = 4 pi / r. */
static inline void wsinc_weights(const fast_lattice *l, float g, float *w, float *dw,
                                 int derivatives)
{
    float y = g + l->y0, ca = cosf(l->k[0] * y), sa = sinf(l->k[0] * y);
    float cb = cosf(l->k[1] * y), sb = sinf(l->k[1] * y);
    for (int t = 0; t < l->n; t++) {
        float x = y - l->d[t], s0, c0 = turn(l, 0, t, ca, sa, &s0), s1, c1;
        if (l->half_turns) /* k1 d a whole number of half turns (r = 4): +-sin, +-cos */
            s1 = l->cos_kd[1][t] * sb, c1 = l->cos_kd[1][t] * cb;
        else
            c1 = turn(l, 1, t, cb, sb, &s1);
        float ds, sinc = sinc_of(l->k[1] * x, s1, c1, &ds), bell = 1 + c0;
        int in = fabsf(x) < l->radius;
        w[t] = in ? bell * sinc : 0;
        if (derivatives) dw[t] = in ? -l->k[0] * s0 * sinc + bell * l->k[1] * ds : 0;
    }
    normalise(l, w, dw, derivatives);
}

/* The windowed sinc sinc(pi x) w(x / R), sin(pi x) = cos(pi d) sin(pi y) (d whole), the
 * window of the kind given (RB_WINDOW_*, a constant where it is inlined): a cosine sum in
 * c = cos(k0 x), k0 = omega / R; Lanczos sinc(k0 x), k0 = pi / R; Welch; Kaiser. */
static inline void sinc_weights(const fast_lattice *l, float g, float *w, float *dw,
                                int derivatives, int window)
{
    const float pi = (float)RB_PI, inv_r = 1 / l->radius, *b = l->window;
    float y = g + l->y0, sy = sinf(pi * y), cy = cosf(pi * y), sa = 0, ca = 0;
    if (window == RB_WINDOW_COSINES || window == RB_WINDOW_LANCZOS)
        sa = sinf(l->k[0] * y), ca = cosf(l->k[0] * y);
    for (int t = 0; t < l->n; t++) {
        float x = y - l->d[t], v = x * inv_r, sign = l->cos_kd[1][t];
        float ds, sinc = sinc_of(pi * x, sign * sy, sign * cy, &ds), win, dwin = 0; /* d/dx */
        if (window == RB_WINDOW_COSINES) {
            float s, c = turn(l, 0, t, ca, sa, &s);
            win = ((b[3] * c + b[2]) * c + b[1]) * c + b[0];
            if (derivatives) dwin = -l->k[0] * s * ((3 * b[3] * c + 2 * b[2]) * c + b[1]);
        } else if (window == RB_WINDOW_LANCZOS) {
            float s, c = turn(l, 0, t, ca, sa, &s), d;
            win = sinc_of(l->k[0] * x, s, c, &d);
            dwin = l->k[0] * d;
        } else if (window == RB_WINDOW_WELCH) {
            win = 1 - v * v;
            dwin = -2 * v * inv_r;
        } else {
            float q = l->kaiser_q * (1 - v * v), i1 = 0;
            win = 0;
            for (int k = l->terms - 1; k >= 0; k--) {
                win = win * q + l->series[0][k];
                if (derivatives) i1 = i1 * q + l->series[1][k];
            }
            dwin = -v * i1 * inv_r;
        }
        int in = fabsf(x) < l->radius;
        w[t] = in ? sinc * win : 0;
        if (derivatives) dw[t] = in ? pi * ds * win + sinc * dwin : 0;
    }
    normalise(l, w, dw, derivatives);
}
#define SINC_WINDOW(name, window)                                                              \
    static inline void name(const fast_lattice *l, float g, float *w, float *dw,               \
                            int derivatives)                                                   \
    {                                                                                          \
        sinc_weights(l, g, w, dw, derivatives, window);                                        \
    }
SINC_WINDOW(sinc_cosines, RB_WINDOW_COSINES)
SINC_WINDOW(sinc_lanczos, RB_WINDOW_LANCZOS)
SINC_WINDOW(sinc_welch, RB_WINDOW_WELCH)
SINC_WINDOW(sinc_kaiser, RB_WINDOW_KAISER)

/* The pass-band design, linear in the offset g between its rows j / J: w_t = a_t + (g - j / J)
 * s_t on row j, the slopes s_t its derivatives. */
static inline void passband_weights(const fast_lattice *l, float g, float *w, float *dw,
                                    int derivatives)
{
    int n = l->n, rows = l->terms, row = (int)(g * rows);
    row = row < rows ? row : rows - 1;
    const float *a = l->rows + row * n, *slope = l->rows + (rows + 1 + row) * n;
    float along = g - (float)row / rows;
    for (int t = 0; t < n; t++) {
        w[t] = a[t] + along * slope[t];
        if (derivatives) dw[t] = slope[t];
    }
}

/* Each axis function without and with derivatives (a constant there, so that the value-only
 * job does none of their work): NAME_pair[derivatives]. */
#define AXIS_PAIR(name)                                                                        \
    static void name##_v(const fast_lattice *l, float g, float *w, float *dw)                  \
    {                                                                                          \
        name(l, g, w, dw, 0);                                                                  \
    }                                                                                          \
    static void name##_d(const fast_lattice *l, float g, float *w, float *dw)                  \
    {                                                                                          \
        name(l, g, w, dw, 1);                                                                  \
    }                                                                                          \
    static axis_fn *const name##_pair[2] = {name##_v, name##_d};
AXIS_PAIR(gauss_weights)
AXIS_PAIR(cosbell_weights)
AXIS_PAIR(wsinc_weights)
AXIS_PAIR(passband_weights)
AXIS_PAIR(sinc_cosines)
AXIS_PAIR(sinc_lanczos)
AXIS_PAIR(sinc_welch)
AXIS_PAIR(sinc_kaiser)

/* One point: value (and gradient, world units) by the separable contraction of N^3 taps; the
 * weights inlined as polynomials of degree D, or (D < 0) by the filter's axis function. */
#define FAST_POINT(N, D, VALUE_ONLY)                                                           \
    do {                                                                                       \
        float w[3][N], dw[3][N];                                                               \
        int k[3];                                                                              \
        for (int a = 0; a < 3; a++) {                                                          \
            float u = (xyz[3 * i + a] - l->origin[a]) * l->inv_spacing[a], fl = floorf(u);     \
            k[a] = (int)fl + 1 + l->pad;                                                       \
            if (D >= 0) poly_weights(l, N, D >= 0 ? D : 0, u - fl, w[a], dw[a], !VALUE_ONLY);  \
            else l->weights[!VALUE_ONLY](l, u - fl, w[a], dw[a]);                              \
        }                                                                                      \
        const float *base = l->padded + ((long)k[2] * l->m[1] + k[1]) * l->m[0] + k[0];       \
        float v = 0, gx = 0, gy = 0, gz = 0;                                                   \
        for (int c = 0; c < N; c++) {                                                          \
            float vy = 0, dxy = 0, dyy = 0;                                                    \
            for (int b = 0; b < N; b++) {                                                      \
                const float *row = base + ((long)c * l->m[1] + b) * l->m[0];                   \
                float sx = 0, sdx = 0;                                                         \
                for (int t = 0; t < N; t++) {                                                  \
                    sx += row[t] * w[0][t];                                                    \
                    if (!VALUE_ONLY) sdx += row[t] * dw[0][t];                                 \
                }                                                                              \
                vy += w[1][b] * sx;                                                            \
                if (!VALUE_ONLY) dxy += w[1][b] * sdx, dyy += dw[1][b] * sx;                   \
            }                                                                                  \
            v += w[2][c] * vy;                                                                 \
            if (!VALUE_ONLY) gx += w[2][c] * dxy, gy += w[2][c] * dyy, gz += dw[2][c] * vy;    \
        }                                                                                      \
        if (VALUE_ONLY) {                                                                      \
            out[i] = v;                                                                        \
        } else {                                                                               \
            out[4 * i] = v, out[4 * i + 1] = gx * l->inv_spacing[0];                           \
            out[4 * i + 2] = gy * l->inv_spacing[1], out[4 * i + 3] = gz * l->inv_spacing[2];  \
        }                                                                                      \
    } while (0)

typedef void (*fast_probe_fn)(const fast_lattice *, const float *, long, int, float *);

#define FAST_PROBE(name, N, D)                                                                 \
    static void name(const fast_lattice *l, const float *xyz, long n, int value_only,          \
                     float *out)                                                               \
    {                                                                                          \
        if (value_only) {                                                                      \
            _Pragma("omp parallel for simd schedule(static)")                                  \
            for (long i = 0; i < n; i++) FAST_POINT(N, D, 1);                                  \
        } else {                                                                               \
            _Pragma("omp parallel for simd schedule(static)")                                  \
            for (long i = 0; i < n; i++) FAST_POINT(N, D, 0);                                  \
        }                                                                                      \
    }
/* The loops: the polynomial families' (taps, degree), and every tap count with an axis function. */
#define POLY_SHAPES(X) X(1, 0) X(2, 1) X(3, 2) X(4, 3) X(5, 4) X(6, 5) X(7, 6) X(8, 7) X(6, 3) X(8, 3)
#define TAP_COUNTS(X) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15)
#define POLY_LOOP(N, D) FAST_PROBE(poly_##N##_##D, N, D)
#define AXIS_LOOP(N) FAST_PROBE(axis_##N, N, -1)
POLY_SHAPES(POLY_LOOP)
TAP_COUNTS(AXIS_LOOP)
#define POLY_ENTRY(N, D) {N, D, poly_##N##_##D},
#define AXIS_ENTRY(N) {N, -1, axis_##N},
static const struct {
    int n, degree;
    fast_probe_fn fn;
} shapes[] = {POLY_SHAPES(POLY_ENTRY) TAP_COUNTS(AXIS_ENTRY)};

/* The polynomial families: tap t's weight h(g + start - 1 - t) on g in [0, 1) is one polynomial
 * of the profile's degree (the cells' knots fall on g = 0, 1), found from its values at
 * Chebyshev nodes by Newton's divided differences, in double. */
static const char *setup_poly(const rb_filter *f, fast_lattice *l)
{
    int D = l->degree;
    for (int t = 0; t < l->n; t++) {
        double node[MAX_DEGREE + 1], c[MAX_DEGREE + 1], p[MAX_DEGREE + 1] = {0}, dh;
        for (int i = 0; i <= D; i++) {
            node[i] = (1 - cos(RB_PI * (i + 0.5) / (D + 1))) / 2;
            c[i] = rb_filter_weight(f, node[i] + l->start - 1 - t, &dh);
        }
        for (int k = 1; k <= D; k++)
            for (int i = D; i >= k; i--) c[i] = (c[i] - c[i - 1]) / (node[i] - node[i - k]);
        p[0] = c[D];
        for (int k = D - 1; k >= 0; k--) { /* p = p (g - node_k) + c_k */
            for (int i = D - k; i >= 1; i--) p[i] = p[i - 1] - node[k] * p[i];
            p[0] = c[k] - node[k] * p[0];
        }
        for (int i = 0; i <= D; i++) l->poly[t][i] = (float)p[i];
        if (l->n == 2 && D == 1 && fabs(p[0] - (t == 0)) + fabs(p[1] - (t ? 1 : -1)) > 1e-12)
            return "two linear taps that are not the tent's"; /* poly_weights takes the tent's */
    }
    return NULL;
}

static const char *setup_gauss(const rb_filter *f, fast_lattice *l)
{
    double a = 1 / (2 * f->p[0] * f->p[0]);
    l->gauss_a = (float)a, l->gauss_h = (float)exp(-a);
    for (int m = 0; m < l->n; m++) l->gauss_q[m] = (float)exp(-2 * m * a);
    return NULL;
}

static const char *setup_wsinc(const rb_filter *f, fast_lattice *l) /* the cosine bell too */
{
    l->k[0] = (float)(RB_PI / f->p[0]), l->k[1] = (float)(4 * RB_PI / f->p[0]);
    return NULL;
}

/* The window's words (src/catalogue/windows.c); Kaiser's series to the term below float's
 * digits at q = alpha^2 / 4 (no less, and while its terms grow). */
static const char *setup_sinc(const rb_filter *f, fast_lattice *l)
{
    const double *t = f->table, R = f->p[0];
    l->k[1] = (float)RB_PI;
    if (t[0] == RB_WINDOW_COSINES) l->k[0] = (float)(t[5] / R);
    if (t[0] == RB_WINDOW_LANCZOS) l->k[0] = (float)(RB_PI / R);
    for (int i = 0; i < 4; i++) l->window[i] = (float)t[1 + i];
    if (t[0] != RB_WINDOW_KAISER) return NULL;
    double alpha = t[1], q = alpha * alpha / 4, i0 = t[2], term = 1; /* i0: 1 / I0(alpha) */
    l->kaiser_q = (float)q;
    for (int k = 0; k < SERIES_TERMS; k++) {
        l->series[0][k] = (float)(term * i0);
        l->series[1][k] = (float)(alpha * alpha * term / (2 * (k + 1)) * i0);
        l->terms = k + 1;
        if (term * pow(q, k) * i0 < 1e-9 && (double)k * k > q) break;
        term /= (double)(k + 1) * (k + 1);
    }
    return NULL;
}

static const char *setup_passband(const rb_filter *f, fast_lattice *l)
{
    int n = l->n, rows = (int)f->p[2];
    size_t count = RB_PASSBAND_TABLE(n, rows);
    l->terms = rows;
    if (!(l->rows = malloc(count * sizeof(float)))) return "out of memory for the pass-band rows";
    for (size_t i = 0; i < count; i++) l->rows[i] = (float)(f->norm * f->table[i]);
    return NULL;
}

/* The float loops, a family (and for the sinc a window kind) each: its axis function (NULL:
 * the polynomials of the fraction, inlined), the polynomials' degree (-1: the table's), and
 * what it needs made once. */
static const struct {
    const char *family;
    int window;
    axis_fn *const *weights;
    int degree;
    const char *(*setup)(const rb_filter *kernel, fast_lattice *l); /* NULL, or why not */
} loops[] = {
    {"tent", -1, NULL, 1, setup_poly},
    {"cubic", -1, NULL, 3, setup_poly},
    {"bspline", -1, NULL, -1, setup_poly},
    {"omoms", -1, NULL, -1, setup_poly},
    {"spline", -1, NULL, -1, setup_poly},
    {"gauss", -1, gauss_weights_pair, 0, setup_gauss},
    {"cosbell", -1, cosbell_weights_pair, 0, setup_wsinc},
    {"wsinc", -1, wsinc_weights_pair, 0, setup_wsinc},
    {"passband", -1, passband_weights_pair, 0, setup_passband},
    {"sinc", RB_WINDOW_COSINES, sinc_cosines_pair, 0, setup_sinc},
    {"sinc", RB_WINDOW_LANCZOS, sinc_lanczos_pair, 0, setup_sinc},
    {"sinc", RB_WINDOW_WELCH, sinc_welch_pair, 0, setup_sinc},
    {"sinc", RB_WINDOW_KAISER, sinc_kaiser_pair, 0, setup_sinc},
};

/* The float loop of the kernel filter into *fn with its lattice's filter part, or why there
 * is none (NULL: there is; l->rows may need freeing either way). */
static const char *fast_loop(const rb_filter *kernel, fast_lattice *l, fast_probe_fn *fn)
{
    const char *family = rb_family_name(kernel->family);
    if (rb_family_symmetry(kernel->family) != RB_SEPARABLE)
        return "a spherical family (its radial path has none)";
    if (!rb_filter_weights_exact(kernel))
        return "the texture unit's weights (weights=8bit, texture) have none";
    size_t i = 0;
    while (i < RB_COUNT(loops) && (strcmp(loops[i].family, family) ||
                                   (loops[i].window >= 0 && loops[i].window != kernel->table[0])))
        i++;
    if (i == RB_COUNT(loops)) return "its family has none";
    l->n = (int)rb_filter_axis_taps(kernel);
    l->weights = loops[i].weights;
    l->degree = !l->weights ? (loops[i].degree >= 0 ? loops[i].degree : (int)kernel->table[2] - 1) : -1;
    l->start = kernel->center + kernel->radius;
    l->center = (int)floor(kernel->center + kernel->radius);
    l->y0 = (float)(kernel->center + kernel->radius - 1 - l->center);
    l->radius = (float)kernel->radius, l->norm = (float)kernel->norm, l->by_sum = kernel->by_sum != 0;
    l->pad = (int)ceil(kernel->radius + fabs(kernel->center)) + 1;
    *fn = NULL;
    for (size_t s = 0; s < RB_COUNT(shapes); s++)
        if (shapes[s].n == l->n && shapes[s].degree == l->degree) *fn = shapes[s].fn;
    if (!*fn) return "no loop of its taps";
    for (int t = 0; t < l->n; t++) l->d[t] = (float)(t - l->center);
    const char *why = loops[i].setup(kernel, l);
    if (why) return why;
    for (int k = 0; k < 2; k++)
        for (int t = 0; t < l->n; t++)
            l->cos_kd[k][t] = (float)cos(l->k[k] * (double)l->d[t]),
            l->sin_kd[k][t] = (float)sin(l->k[k] * (double)l->d[t]);
    l->half_turns = 1;
    for (int t = 0; t < l->n; t++) l->half_turns &= fabsf(l->sin_kd[1][t]) < 1e-6f;
    return NULL;
}

/* The volume's samples (a prefiltered filter's coefficients) inside a zero border of l->pad,
 * and its world mapping, the origin moved by l->start. */
static int pad_lattice(const rb_volume *v, fast_lattice *l)
{
    for (int a = 0; a < 3; a++) {
        l->m[a] = v->n[a] + 2 * l->pad;
        l->origin[a] = (float)(v->origin[a] + l->start * v->spacing[a]);
        l->inv_spacing[a] = (float)(1 / v->spacing[a]);
    }
    l->padded = calloc((size_t)l->m[0] * l->m[1] * l->m[2], sizeof(float));
    if (!l->padded) return rb_no_memory("the padded lattice");
    for (int z = 0; z < v->n[2]; z++)
        for (int y = 0; y < v->n[1]; y++)
            memcpy(l->padded + (((long)z + l->pad) * l->m[1] + y + l->pad) * l->m[0] + l->pad,
                   v->samples + ((long)z * v->n[1] + y) * v->n[0], v->n[0] * sizeof(float));
    return RB_OK;
}

/* The seeded points of a count, shared by the jobs of that count (double for the double loop,
 * float for the float loop), and an output buffer they share too (runs are one at a time). */
typedef struct {
    long n;
    double *xyz;
    float *xyz_float, *out;
} point_set;

static point_set *points_of(point_set *sets, long n)
{
    int i = 0;
    while (i < MAX_JOBS && sets[i].n && sets[i].n != n) i++;
    if (i == MAX_JOBS) return NULL;
    point_set *p = &sets[i];
    if (p->n) return p;
    p->xyz = rb_probe_random_points((size_t)n, 1);
    p->xyz_float = malloc((size_t)n * 3 * sizeof(float));
    p->out = malloc((size_t)n * 4 * sizeof(float));
    if (!p->xyz || !p->xyz_float || !p->out) {
        free(p->xyz), free(p->xyz_float), free(p->out);
        memset(p, 0, sizeof *p);
        return NULL;
    }
    for (long k = 0; k < 3 * n; k++) p->xyz_float[k] = (float)p->xyz[k];
    p->n = n;
    return p;
}

/* A prepared job. */
typedef struct {
    int value_only;
    long n;
    const point_set *points;
    rb_reconstruction recon; /* openmp */
    fast_probe_fn fast;      /* openmp-float */
    fast_lattice lattice;
} job;

static void release_job(job *j)
{
    rb_reconstruction_release(&j->recon);
    free(j->lattice.padded), free(j->lattice.rows);
    memset(j, 0, sizeof *j);
}

/* The double loop at the first n points into out. */
static void run_double(const job *j, long n, float *out)
{
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; i++) {
        double g[3];
        float *o = out + (j->value_only ? i : 4 * i);
        o[0] = (float)rb_reconstruction_at(&j->recon, j->points->xyz + 3 * i, j->value_only ? NULL : g);
        if (!j->value_only)
            for (int a = 0; a < 3; a++) o[1 + a] = (float)g[a];
    }
}

static void run_job(const job *j, long n)
{
    if (j->fast) j->fast(&j->lattice, j->points->xyz_float, n, j->value_only, j->points->out);
    else run_double(j, n, j->points->out);
}

/* The float loop against the double reconstruction at its first points, taken at the lattice
 * positions the float loop computes (each within TOLERANCE of a sample of the exact one): the
 * difference of the weights and sums alone, where float positions would add the gradient's
 * jumps at the knots (the pass-band's rows) and the Hessian times a float's rounding. The
 * largest difference, scaled, or infinity for a position off. */
static double check_fast(const job *j)
{
    const fast_lattice *l = &j->lattice;
    const rb_volume *v = &j->recon.lattice;
    long n = j->n < CHECK_POINTS ? j->n : CHECK_POINTS;
    int per = j->value_only ? 1 : 4;
    double worst = 0;
    run_job(j, n);
    for (long i = 0; i < n; i++) {
        double u[3], g[3], ref[4];
        for (int a = 0; a < 3; a++) {
            float x = j->points->xyz_float[3 * i + a], at = (x - l->origin[a]) * l->inv_spacing[a];
            u[a] = at + l->start;
            if (!(fabs(u[a] - (j->points->xyz[3 * i + a] - v->origin[a]) / v->spacing[a]) <= TOLERANCE))
                return INFINITY;
        }
        const rb_grid grid = {v->samples, v->n[0], v->n[1], v->n[2], RB_EDGE_ZERO};
        ref[0] = rb_reconstruct_gradient(&j->recon.kernel, &grid, RB_GRADIENT_EXACT, u[0], u[1],
                                         u[2], j->value_only ? NULL : g);
        for (int a = 0; a < 3 && !j->value_only; a++) ref[1 + a] = g[a] / v->spacing[a];
        for (int c = 0; c < per; c++) {
            double e = fabs(j->points->out[per * i + c] - ref[c]) / fmax(1, fabs(ref[c]));
            worst = isnan(e) || e > worst ? e : worst; /* a NaN stays */
        }
    }
    return worst;
}

/* `prepare IMPL JOB SPEC POINTS`: writes the answer line. */
static void prepare(const rb_volume *v, const char *line, job *jobs, int *count, point_set *sets)
{
    char impl[64], name[64], spec[256];
    long n;
    rb_filter f;
    if (sscanf(line, "prepare %63s %63s %255s %ld", impl, name, spec, &n) != 4 || n < 1 ||
        (strcmp(name, "probe") && strcmp(name, "probe-value")) ||
        (strcmp(impl, "openmp") && strcmp(impl, "openmp-float"))) {
        printf("error bad request '%s'\n", line);
        return;
    }
    if (*count == MAX_JOBS || rb_filter_parse(spec, &f)) {
        printf("error cannot prepare %s (at most %d jobs, a valid filter spec)\n", spec, MAX_JOBS);
        return;
    }
    job *j = &jobs[*count];
    memset(j, 0, sizeof *j);
    j->value_only = strcmp(name, "probe-value") == 0, j->n = n;
    int fast = strcmp(impl, "openmp-float") == 0;
    if (rb_reconstruction_make(&j->recon, v, &f, RB_EDGE_ZERO) || !(j->points = points_of(sets, n))) {
        printf("error cannot set up %s %s at %ld points\n", impl, spec, n);
        release_job(j);
        return;
    }
    const char *why = fast ? fast_loop(&j->recon.kernel, &j->lattice, &j->fast) : NULL;
    if (why) {
        printf("declined no float loop for %s: %s\n", spec, why);
        release_job(j);
        return;
    }
    if (fast && pad_lattice(&j->recon.lattice, &j->lattice)) {
        printf("error cannot set up %s %s at %ld points\n", impl, spec, n);
        release_job(j);
        return;
    }
    double worst = fast ? check_fast(j) : 0;
    if (!(worst <= TOLERANCE)) {
        printf("declined its float results differ from the double reconstruction's by %.3g "
               "(allowed %g)\n", worst, TOLERANCE);
        release_job(j);
        return;
    }
    fprintf(stderr, "baseline-omp: %s %s %s ready (%d threads; within %.2g of the double loop)\n",
            impl, name, spec, omp_get_max_threads(), worst);
    printf("ready %d\n", (*count)++);
}

int main(int argc, char **argv)
{
    (void)argv;
    if (argc != 1) {
        fputs("usage: baseline-omp (run by `reconbench time --baseline`, protocol in "
              "src/study/baseline.h)\n", stderr);
        return RB_ERR_INPUT;
    }
    rb_volume v;
    static job jobs[MAX_JOBS];
    static point_set sets[MAX_JOBS];
    int count = 0;
    char line[1024];
    if (rb_volume_parse("ml", &v) || rb_volume_load(&v)) return RB_ERR_RUNTIME;
    printf("implementations openmp openmp-float\n");
    fflush(stdout);
    while (fgets(line, sizeof line, stdin)) {
        line[strcspn(line, "\n")] = '\0';
        int id;
        if (strncmp(line, "prepare ", 8) == 0) {
            prepare(&v, line, jobs, &count, sets);
        } else if (sscanf(line, "run %d", &id) == 1 && id >= 0 && id < count) {
            double t0 = omp_get_wtime();
            run_job(&jobs[id], jobs[id].n);
            printf("ms %.17g\n", (omp_get_wtime() - t0) * 1e3);
        } else {
            printf("error bad request '%s'\n", line);
        }
        fflush(stdout);
    }
    for (int i = 0; i < count; i++) release_job(&jobs[i]);
    for (int i = 0; i < MAX_JOBS; i++) free(sets[i].xyz), free(sets[i].xyz_float), free(sets[i].out);
    rb_volume_free(&v);
    return RB_OK;
}
