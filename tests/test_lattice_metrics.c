/* Metrics on a lattice (issue 28, SPEC §17) against mathematics computed here, nothing shared
 * with src/jobs/metrics.c but the filters' weights:
 * - the Nyquist regions' quadrature: volume the density, second moment Conway & Sloane's G;
 * - S: an iterated Gauss–Legendre integral, written from the regions' inequalities, of the
 *   closed-form gain prod_xi sinc(w . xi) (over the sampled kernel's transform when prefiltered);
 * - E: h^2 integrated in the space domain between the knot planes, where it is a polynomial,
 *   and bcc-linear's in closed form; prefiltered, the dual lattice's sum of |gain|^2 truncated;
 * - the approximation orders 2, 4, 3 of the box splines (2 unprefiltered: 1 - gain ~ |w|^2). */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/lattice.h"
#include "jobs/metrics.h"

#include <stdlib.h>
#include <string.h>

static rb_metrics_ctx ctx;

static int open_device(void **state)
{
    tu_setup_device(state);
    rb_metrics_init(&ctx, &tu_cl);
    return 0;
}

/* ---- Gauss–Legendre and an iterated integral over panels ---- */

#define GL_MAX 24

/* n-point Gauss–Legendre on [-1, 1] by Newton's method on P_n. */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double t = cos(TU_PI * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1, p1 = t;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = n * (t * p1 - p0) / (t * t - 1);
            double step = p1 / dp;
            t -= step;
            if (fabs(step) < 1e-16) break;
        }
        x[i] = t, w[i] = 2 / ((1 - t * t) * dp * dp);
    }
}

/* A region (or a support) as iterated limits: along axis a, given the coordinates before it in
 * p, the range [lo, hi] and the points inside it where the inner integral may not be smooth. */
typedef struct {
    void (*limits)(int axis, const double *p, double *lo, double *hi, double *breaks, int *count);
    double (*f)(const double *p, const void *ctx);
    const void *ctx;
    int order;
} iterated;

static int by_value(const void *a, const void *b)
{
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

static double integrate_axis(const iterated *it, int axis, double *p)
{
    double lo, hi, cut[512], x[GL_MAX], w[GL_MAX], sum = 0;
    int count = 0;
    it->limits(axis, p, &lo, &hi, cut, &count);
    cut[count++] = lo, cut[count++] = hi;
    qsort(cut, count, sizeof *cut, by_value);
    gauss_legendre(it->order, x, w);
    for (int c = 0; c + 1 < count; c++) {
        double a = fmax(cut[c], lo), b = fmin(cut[c + 1], hi);
        if (b - a < 1e-14) continue;
        for (int q = 0; q < it->order; q++) {
            p[axis] = (a + b) / 2 + (b - a) / 2 * x[q];
            sum += (b - a) / 2 * w[q] * (axis == 2 ? it->f(p, it->ctx) : integrate_axis(it, axis + 1, p));
        }
    }
    return sum;
}

static double integrate(const iterated *it)
{
    double p[3] = {0, 0, 0};
    return integrate_axis(it, 0, p);
}

/* ---- the Nyquist regions, from their inequalities (SPEC §17, units of 1 / h) ---- */

/* CC: the cube |w_i| <= 1/2. */
static void cube_limits(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    (void)axis, (void)p;
    *lo = -0.5, *hi = 0.5;
    breaks[(*count)++] = 0;
}

/* BCC's (its dual FCC's Voronoi cell): the rhombic dodecahedron |w_i| + |w_j| <= 1. */
static void rhombic_limits(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    double x = fabs(p[0]), y = fabs(p[1]);
    *hi = axis == 0 ? 1 : axis == 1 ? 1 - x : 1 - fmax(x, y);
    *lo = -*hi;
    breaks[(*count)++] = 0;
    if (axis == 0) breaks[(*count)++] = 0.5, breaks[(*count)++] = -0.5; /* where |y| = x leaves */
    if (axis == 1) breaks[(*count)++] = x, breaks[(*count)++] = -x;
}

/* FCC's (its dual BCC's Voronoi cell): the truncated octahedron |w_i| <= 1,
 * |w_x| + |w_y| + |w_z| <= 3/2. */
static void octahedron_limits(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    double x = fabs(p[0]), y = fabs(p[1]);
    *hi = axis == 0 ? 1 : axis == 1 ? fmin(1, 1.5 - x) : fmin(1, 1.5 - x - y);
    *lo = -*hi;
    breaks[(*count)++] = 0;
    if (axis == 0) breaks[(*count)++] = 0.5, breaks[(*count)++] = -0.5;
    if (axis == 1) breaks[(*count)++] = 0.5 - x, breaks[(*count)++] = x - 0.5;
}

typedef void (*limits_fn)(int, const double *, double *, double *, double *, int *);
static const limits_fn region[RB_LATTICE_KINDS] = {cube_limits, rhombic_limits, octahedron_limits};

static double one(const double *p, const void *ctx) { return (void)p, (void)ctx, 1; }

static double squared_norm(const double *p, const void *ctx)
{
    return (void)ctx, p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
}

/* The regions written here are what they should be: volumes the densities 1, 2, 4; second
 * moments G = int |w|^2 / (3 V^(5/3)): 1/12, 2^(-11/3) (rhombic dodecahedron) and
 * 19 / (192 2^(1/3)) (truncated octahedron) (Conway & Sloane, "Sphere Packings", ch. 2). And the
 * metrics' nodes of the regions (rb_lattice_nyquist_nodes) lie inside them with the same
 * volume and moment. */
static void test_nyquist_regions(void **state)
{
    (void)state;
    const double G[RB_LATTICE_KINDS] = {1.0 / 12, pow(2, -11.0 / 3), 19 / (192 * cbrt(2))};
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        const char *name = rb_lattice(kind)->name;
        double V = rb_lattice_density(kind, 1);
        iterated vol = {region[kind], one, NULL, 12}, mom = {region[kind], squared_norm, NULL, 12};
        tu_assert_close(integrate(&vol), V, 1e-13, 1, name);
        tu_assert_close(integrate(&mom) / (3 * pow(V, 5.0 / 3)), G[kind], 1e-13, 1, name);
        double *p, *w, sum = 0, m2 = 0;
        int n = rb_lattice_nyquist_nodes(kind, 8, &p, &w);
        assert_true(n > 0);
        for (int i = 0; i < n; i++) {
            double lo, hi, breaks[8];
            int count = 0;
            for (int a = 0; a < 3; a++) {
                region[kind](a, p + 3 * i, &lo, &hi, breaks, &count);
                assert_true(p[3 * i + a] >= lo - 1e-12 && p[3 * i + a] <= hi + 1e-12);
            }
            sum += w[i], m2 += w[i] * squared_norm(p + 3 * i, NULL);
        }
        tu_assert_close(sum, V, 1e-12, 1, name);
        tu_assert_close(m2 / (3 * pow(V, 5.0 / 3)), G[kind], 1e-12, 1, name);
        free(p), free(w);
    }
}

/* ---- the lattice families' gains, from SPEC §17 ---- */

/* The box spline's directions (h = 1): BCC's four (1/2)(±1, ±1, 1), FCC's six (1/2)(1, ±1, 0)
 * and permutations; the quintic takes BCC's twice. */
typedef struct {
    const char *spec;
    int kind, n;
    double xi[12][3];
    rb_filter f, kernel; /* the filter, and the box spline it divides by the symbol of */
    int prefiltered, trilinear, cubic;
    double p[512][3], phi[512]; /* the sampled kernel: lattice points and weights */
    int sampled;
} family;

static family make_family(const char *spec)
{
    static const double bcc[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    static const double fcc[6][3] = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
    family F;
    memset(&F, 0, sizeof F);
    F.spec = spec;
    F.f = tu_filter(spec);
    F.kind = strncmp(spec, "fcc", 3) == 0 ? RB_LATTICE_FCC : RB_LATTICE_BCC;
    int copies = strncmp(spec, "bcc-quintic", 11) == 0 ? 2 : 1, count = F.kind == RB_LATTICE_FCC ? 6 : 4;
    for (int r = 0; r < copies; r++)
        for (int i = 0; i < count; i++, F.n++)
            for (int a = 0; a < 3; a++) F.xi[F.n][a] = (F.kind == RB_LATTICE_FCC ? fcc : bcc)[i][a] / 2;
    /* bcc-trilinear: the tensor tent of half width 1/2 (e_a / 2 twice) on the lattice of spacing
     * 1/2 that BCC is a quarter of, whose other points are the means of their two BCC
     * neighbours along an axis: h(x) = T(2x) + (1/2) sum T(2x -+ e_a), gain
     * prod sinc^2(w_a / 2) (1 + sum_a cos(pi w_a)) / 4. fcc-trilinear: FCC a half of that
     * lattice, the means of six: h(x) = T(2x) + (1/6) sum T(2x -+ e_a), gain
     * prod sinc^2(w_a / 2) (1/2 + (1/6) sum_a cos(pi w_a)) */
    if ((F.trilinear = strstr(spec, "trilinear") != NULL))
        for (int n = F.n = 0; n < 6; n++, F.n++)
            for (int a = 0; a < 3; a++) F.xi[n][a] = a == n / 2 ? 0.5 : 0;
    /* bcc-cubic: the tricubic B-spline (e_a four times each) with the taps 7/3 at 0 and -1/6 at the
     * 8 nearest BCC points (+-1/2, +-1/2, +-1/2): gain prod sinc^4(w_a) (7/3 - (4/3) prod cos(pi w_a)) */
    if ((F.cubic = strcmp(spec, "bcc-cubic") == 0))
        for (int n = F.n = 0; n < 12; n++, F.n++)
            for (int a = 0; a < 3; a++) F.xi[n][a] = a == n / 4;
    F.prefiltered = strstr(spec, "prefilter=yes") != NULL;
    char plain[64];
    snprintf(plain, sizeof plain, "%.*s", (int)strcspn(spec, ":"), spec);
    F.kernel = tu_filter(plain);
    /* the lattice points within 3 of 0: BCC Z^3 u Z^3 + 1/2; FCC m/2 with m's sum even */
    for (int m = 0; m < 13 * 13 * 13 && F.prefiltered; m++) {
        int i = m % 13 - 6, j = m / 13 % 13 - 6, k = m / 169 - 6;
        int on = F.kind == RB_LATTICE_BCC ? (i & 1) == (j & 1) && (j & 1) == (k & 1) : ((i + j + k) & 1) == 0;
        double x = i / 2.0, y = j / 2.0, z = k / 2.0, g[3];
        double v = on ? rb_box_weight(&F.kernel, x, y, z, g) : 0;
        if (v != 0) F.p[F.sampled][0] = x, F.p[F.sampled][1] = y, F.p[F.sampled][2] = z, F.phi[F.sampled++] = v;
    }
    return F;
}

static double sinc(double t) { return t == 0 ? 1 : sin(TU_PI * t) / (TU_PI * t); }

static double box_transform(const family *F, const double *w)
{
    double cosines = cos(TU_PI * w[0]) + cos(TU_PI * w[1]) + cos(TU_PI * w[2]);
    double g = F->cubic       ? 7.0 / 3 - 4.0 / 3 * cos(TU_PI * w[0]) * cos(TU_PI * w[1]) * cos(TU_PI * w[2])
               : !F->trilinear ? 1
               : F->kind == RB_LATTICE_BCC ? (1 + cosines) / 4
                                           : 0.5 + cosines / 6;
    for (int i = 0; i < F->n; i++) g *= sinc(w[0] * F->xi[i][0] + w[1] * F->xi[i][1] + w[2] * F->xi[i][2]);
    return g;
}

/* The sampled kernel's transform (1 unprefiltered): periodic on the dual lattice. */
static double symbol(const family *F, const double *w)
{
    double sum = F->prefiltered ? 0 : 1;
    for (int q = 0; q < F->sampled; q++)
        sum += F->phi[q] * cos(2 * TU_PI * (w[0] * F->p[q][0] + w[1] * F->p[q][1] + w[2] * F->p[q][2]));
    return sum;
}

static double gain(const family *F, const double *w) { return box_transform(F, w) / symbol(F, w); }

static double squared_gain(const double *w, const void *F)
{
    double g = gain(F, w);
    return g * g;
}

/* The mean of |gain|^2 over the Nyquist region. */
static double inband(const family *F)
{
    iterated it = {region[F->kind], squared_gain, F, 20};
    return integrate(&it) / rb_lattice_density(F->kind, 1);
}

/* ---- E in the space domain: h^2 between the knot planes ---- */

/* BCC's knot planes x_i +- x_j in Z: along z the breaks Z +- x, Z +- y; the inner integral's
 * along y, Z +- x (its own planes and where two of z's meet) and Z / 2; along x, Z / 2. */
static void bcc_support(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    *lo = -2, *hi = 2;
    for (int n = -4; n <= 4; n++) {
        if (axis == 0) breaks[(*count)++] = n / 2.0;
        if (axis == 1) breaks[(*count)++] = n + p[0], breaks[(*count)++] = n - p[0], breaks[(*count)++] = n / 2.0;
        if (axis == 2)
            for (int s = -1; s <= 1; s += 2) breaks[(*count)++] = n + s * p[0], breaks[(*count)++] = n + s * p[1];
    }
}

/* FCC's knot planes 2 x_i in Z and 2 (x +- y +- z) in Z: along z the breaks Z/2 and
 * Z/2 +- x +- y; along y, Z/4 and Z/4 +- x; along x, Z/8. */
static void fcc_support(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    *lo = -1, *hi = 1;
    for (int n = -8; n <= 8; n++) {
        if (axis == 0) breaks[(*count)++] = n / 8.0;
        if (axis == 1)
            breaks[(*count)++] = n / 4.0, breaks[(*count)++] = n / 4.0 + p[0], breaks[(*count)++] = n / 4.0 - p[0];
        if (axis == 2 && n % 4 == 0) {
            breaks[(*count)++] = n / 8.0;
            for (int s = -1; s <= 1; s += 2)
                for (int t = -1; t <= 1; t += 2) breaks[(*count)++] = n / 8.0 + s * p[0] + t * p[1];
        }
    }
}

/* bcc-trilinear's tents kink on x_i in Z/2 only; so do bcc-cubic's B-splines (knots Z, shifted
 * by the taps' halves: cubic_support, over their wider reach). */
static void tent_support(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    (void)axis, (void)p;
    *lo = -1, *hi = 1;
    for (int n = -2; n <= 2; n++) breaks[(*count)++] = n / 2.0;
}

static void cubic_support(int axis, const double *p, double *lo, double *hi, double *breaks, int *count)
{
    (void)axis, (void)p;
    *lo = -2.5, *hi = 2.5;
    for (int n = -5; n <= 5; n++) breaks[(*count)++] = n / 2.0;
}

/* The centred B-spline of degree d by its truncated powers: (1/d!) sum_k (-1)^k C(d+1, k)
 * (x + (d+1)/2 - k)_+^d; with `integrated`, its integral from -infinity (the powers raised by
 * one, over (d+1)!). */
static double bspline(int d, double x, int integrated)
{
    double sum = 0, binomial = 1, factorial = 1;
    for (int k = 1; k <= d + integrated; k++) factorial *= k;
    for (int k = 0; k <= d + 1; k++) {
        double t = x + (d + 1) / 2.0 - k;
        if (t > 0) sum += (k % 2 ? -1 : 1) * binomial * pow(t, d + integrated);
        binomial = binomial * (d + 1 - k) / (k + 1);
    }
    return sum / factorial;
}

/* bcc-cubic's E = rho int h^2 = (1 / rho) sum over tap pairs c_t c_u prod_a beta7(d_t - d_u)_a:
 * the tricubic B-spline's autocorrelation is the centred degree-7 B-spline on each axis. */
static double cubic_energy(void)
{
    double d[9][3] = {{0, 0, 0}}, c[9] = {7.0 / 3}, sum = 0;
    for (int t = 1; t < 9; t++)
        for (int a = 0; a < 3; a++) d[t][a] = ((t - 1) >> a) & 1 ? 0.5 : -0.5, c[t] = -1.0 / 6;
    for (int t = 0; t < 9; t++)
        for (int u = 0; u < 9; u++)
            sum += c[t] * c[u] * bspline(7, d[t][0] - d[u][0], 0) * bspline(7, d[t][1] - d[u][1], 0) *
                   bspline(7, d[t][2] - d[u][2], 0);
    return sum / 2;
}

static double squared_weight(const double *p, const void *F)
{
    double g[3], h = rb_box_weight(&((const family *)F)->kernel, p[0], p[1], p[2], g);
    return h * h;
}

/* E = rho int h^2 (the gain's mean square over R^3, Parseval). */
static double space_energy(const family *F)
{
    iterated it = {F->cubic         ? cubic_support
                   : F->trilinear    ? tent_support
                   : F->kind == RB_LATTICE_FCC ? fcc_support
                                               : bcc_support,
                   squared_weight, F, 8};
    return rb_lattice_density(F->kind, 1) * integrate(&it);
}

/* E of a prefiltered family: the mean over the region of sum_k |gain(w + k)|^2 over the dual
 * lattice points k within `reach` (coordinates), short of E by the rest of the sum. */
typedef struct {
    const family *F;
    int reach;
} dual_sum;

/* k . xi is whole for every dual point k (xi is a lattice vector), so each sinc(w . xi + m) is
 * (-1)^m sin(pi w . xi) / (pi (w . xi + m)): one sine a direction for the whole sum. */
static double periodised(const double *w, const void *ctx)
{
    const dual_sum *d = ctx;
    const family *F = d->F;
    double t[12], s[12], sum = 0, A = symbol(F, w);
    for (int n = 0; n < F->n; n++) {
        t[n] = w[0] * F->xi[n][0] + w[1] * F->xi[n][1] + w[2] * F->xi[n][2];
        s[n] = sin(TU_PI * t[n]) / TU_PI;
    }
    for (int i = -d->reach; i <= d->reach; i++)
        for (int j = -d->reach; j <= d->reach; j++)
            for (int k = -d->reach; k <= d->reach; k++) {
                /* the dual of BCC: Z^3 with an even sum; of FCC: Z^3 all of one parity */
                int on = F->kind == RB_LATTICE_BCC ? ((i + j + k) & 1) == 0
                                                    : (i & 1) == (j & 1) && (j & 1) == (k & 1);
                if (!on) continue;
                double g = 1;
                for (int n = 0; n < F->n; n++) {
                    long m = lround(i * F->xi[n][0] + j * F->xi[n][1] + k * F->xi[n][2]);
                    double u = t[n] + m;
                    g *= u == 0 ? 1 : (m & 1 ? -s[n] : s[n]) / u;
                }
                sum += g * g;
            }
    return sum / (A * A);
}

static double truncated_energy(const family *F, int reach)
{
    dual_sum d = {F, reach};
    iterated it = {region[F->kind], periodised, &d, 14};
    return integrate(&it) / rb_lattice_density(F->kind, 1);
}

/* S and P of every lattice family: the metrics' device sum over their nodes against the iterated
 * integral here (1e-8, as issue 28 asks; in float 1e-5), E against the space domain and for
 * bcc-linear against the closed form: h is linear on the 12 pyramids from its centre to the
 * faces of its rhombic-dodecahedron support (volume 2), 1 at the apex, so int h^2 = 2 / 10 and
 * E = rho int h^2 = 2/5; bcc-trilinear's from the tents' products in u = 2x (int T^2 = 8/27,
 * int T T(. - e_a) = 2/27, int T(. - e_a) T(. - e_b) = 1/54 for a != b, 0 for opposite shifts):
 * int h^2 du = 8/27 + 6 (2/27) + (6 (8/27) + 24 / 54) / 4 = 35/27, E = 2 (35/27) / 8 = 35/108;
 * fcc-trilinear's, shares 1/6: 8/27 + 6 (2/27) / 3 + (6 (8/27) + 24 / 54) / 36 = 41/81,
 * E = 4 (41/81) / 8 = 41/162. */
static void test_smoothing_postaliasing_against_quadrature(void **state)
{
    (void)state;
    const char *specs[] = {"bcc-linear", "bcc-trilinear", "bcc-quintic", "bcc-cubic", "fcc-trilinear",
                           "fcc-six", "bcc-quintic:prefilter=yes", "fcc-six:prefilter=yes"};
    const double tol = tu_device_tol(1e-8, 1e-5);
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        family *F = malloc(sizeof *F);
        *F = make_family(specs[i]);
        rb_metrics m;
        assert_int_equal(rb_metrics_compute(&ctx, &F->f, &m), RB_OK);
        double in = inband(F), S = 1 - in;
        tu_assert_close(m.smoothing, S, tol, 1, specs[i]);
        if (!F->prefiltered) {
            double E = space_energy(F);
            if (strcmp(specs[i], "bcc-linear") == 0) tu_assert_close(E, 0.4, 1e-12, 1, "E closed form");
            if (F->trilinear)
                tu_assert_close(E, F->kind == RB_LATTICE_BCC ? 35.0 / 108 : 41.0 / 162, 1e-12, 1, "E closed form");
            if (F->cubic) tu_assert_close(E, cubic_energy(), 1e-12, 1, "bcc-cubic E closed form");
            tu_assert_close(m.postaliasing, E - in, tol, 1, specs[i]);
        } else { /* the truncated dual sum: short of E by its rest, which falls as reach^-5 or
                    faster (here at reach 6: 3e-10 for the quintic, 8.0e-8 for the six-direction) */
            double short_of = m.postaliasing - (truncated_energy(F, 6) - in);
            assert_true(short_of > -tol);
            tu_assert_close(short_of, 0, 1e-7 + tol, 1, specs[i]);
        }
        free(F);
    }
}

/* The step response along x by Fourier: S(x) = 1/2 + int_0^W G(w) sin(2 pi w x) / (pi w) dw, G
 * the gain on the x axis (even), on Gauss panels of 1/2; the tail past W = 40 is below 1e-13
 * where G falls as w^-8 (the quintic's eight directions all have x components +-1/2). */
static double step_response(const family *F, double x)
{
    double gx[GL_MAX], gw[GL_MAX], sum = 0.5;
    gauss_legendre(20, gx, gw);
    for (double a = 0; a < 40; a += 0.5)
        for (int q = 0; q < 20; q++) {
            double w = a + 0.25 + 0.25 * gx[q], omega[3] = {w, 0, 0};
            sum += 0.25 * gw[q] * gain(F, omega) * sin(2 * TU_PI * w * x) / (TU_PI * w);
        }
    return sum;
}

/* O = max (step * h) - 1 along x. The box splines and the trilinear ones weigh every sample >= 0, so
 * their step responses rise monotonically to 1: O = 0. fcc-six:prefilter=yes: FCC projects on
 * the x axis as Z/2 and, the dual points off the axis each zeroing a factor sinc(w . xi) of the
 * directions (0, 1/2, +-1/2), its marginal is the cardinal cubic spline on Z/2 (four of the
 * directions have x components +-1/2, two 0), whose overshoot is 1/2 - sqrt 3 / 4 (its step
 * response at 1: 1/2 + (sqrt 3 / 24)(11 (1 + z) + z + z^2), z = sqrt 3 - 2). The quintic's
 * against its step response by Fourier, maximised by golden section near its first maximum. */
static void test_overshoot(void **state)
{
    (void)state;
    const char *plain[] = {"bcc-linear", "bcc-trilinear", "bcc-quintic", "fcc-trilinear", "fcc-six"};
    for (size_t i = 0; i < RB_COUNT(plain); i++) {
        rb_filter f = tu_filter(plain[i]);
        rb_metrics m;
        assert_int_equal(rb_metrics_compute(&ctx, &f, &m), RB_OK);
        tu_assert_close(m.overshoot, 0, 1e-12, 1, plain[i]);
    }
    rb_filter six = tu_filter("fcc-six:prefilter=yes");
    rb_metrics m;
    assert_int_equal(rb_metrics_compute(&ctx, &six, &m), RB_OK);
    tu_assert_close(m.overshoot, 0.5 - sqrt(3) / 4, 1e-9, 1, "fcc-six:prefilter=yes");
    family *F = malloc(sizeof *F);
    *F = make_family("bcc-quintic:prefilter=yes");
    double best = -1, at = 0;
    for (double x = 0.05; x < 3; x += 0.05) { /* the largest maximum on a coarse scan */
        double v = step_response(F, x);
        if (v > best) best = v, at = x;
    }
    double a = at - 0.05, b = at + 0.05, r = (sqrt(5) - 1) / 2;
    for (int it = 0; it < 60; it++) {
        double c = b - r * (b - a), d = a + r * (b - a);
        if (step_response(F, c) > step_response(F, d)) b = d;
        else a = c;
    }
    assert_int_equal(rb_metrics_compute(&ctx, &F->f, &m), RB_OK);
    tu_assert_close(m.overshoot, step_response(F, (a + b) / 2) - 1, 1e-9, 1, "bcc-quintic:prefilter=yes");
    assert_true(m.overshoot > 0.01);
    free(F);
    /* bcc-cubic's marginal (7/3) B(x) - (2/3) (B(x - 1/2) + B(x + 1/2)), B the cubic B-spline on
     * Z: its step response from B's integral in closed form, maximised by golden section */
    rb_filter cubic = tu_filter("bcc-cubic");
    assert_int_equal(rb_metrics_compute(&ctx, &cubic, &m), RB_OK);
    a = 0, b = 2.5;
    for (int it = 0; it < 80; it++) {
        double c = b - r * (b - a), d = a + r * (b - a);
        double sc = 7.0 / 3 * bspline(3, c, 1) - 2.0 / 3 * (bspline(3, c - 0.5, 1) + bspline(3, c + 0.5, 1));
        double sd = 7.0 / 3 * bspline(3, d, 1) - 2.0 / 3 * (bspline(3, d - 0.5, 1) + bspline(3, d + 0.5, 1));
        if (sc > sd) b = d;
        else a = c;
    }
    double x = (a + b) / 2;
    double top = 7.0 / 3 * bspline(3, x, 1) - 2.0 / 3 * (bspline(3, x - 0.5, 1) + bspline(3, x + 0.5, 1));
    tu_assert_close(m.overshoot, top - 1, 1e-10, 1, "bcc-cubic");
    assert_true(m.overshoot > 0.01);
}

/* Strang–Fix from the transform: the box splines' orders rho = 2 (linear), 4 (quintic) and 3
 * (six-direction) are reached prefiltered (the quasi-interpolants); unprefiltered,
 * 1 - prod sinc(w . xi) ~ (pi^2 / 6) sum (w . xi)^2 leaves 2. */
static void test_orders(void **state)
{
    (void)state;
    const struct {
        const char *spec;
        double order;
    } cases[] = {{"bcc-linear", 2}, {"bcc-trilinear", 2}, {"bcc-quintic", 2}, {"bcc-quintic:prefilter=yes", 4},
                 {"bcc-cubic", 4}, {"fcc-trilinear", 2},
                 {"fcc-six", 2}, {"fcc-six:prefilter=yes", 3}};
    for (size_t i = 0; i < RB_COUNT(cases); i++) {
        rb_filter f = tu_filter(cases[i].spec);
        tu_assert_close(rb_metrics_order(&f), cases[i].order, 0, 1, cases[i].spec);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nyquist_regions),
        cmocka_unit_test(test_smoothing_postaliasing_against_quadrature),
        cmocka_unit_test(test_overshoot),
        cmocka_unit_test(test_orders),
    };
    return cmocka_run_group_tests(tests, open_device, tu_teardown_device);
}
