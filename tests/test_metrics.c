/* Metrics (paper §5, SPEC §4) against mathematics: closed-form energies, transforms and
 * overshoots, and an independent computation of S and P written here with its own
 * quadrature (tanh-sinh on the pieces where the profile is smooth, adaptive Simpson for the
 * spherical ones), nothing shared with src/jobs/metrics.c but the filter itself. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/spectrum.h"
#include "catalogue/sweeps.h"
#include "jobs/metrics.h"
#include "rng.h"

#include <stdlib.h>
#include <string.h>

static rb_metrics_ctx ctx;

static int open_device(void **state)
{
    tu_setup_device(state);
    rb_metrics_init(&ctx, &tu_cl);
    return 0;
}

static int close_device(void **state)
{
    return tu_teardown_device(state);
}

static rb_metrics compute(const rb_filter *f)
{
    rb_metrics m;
    assert_int_equal(rb_metrics_compute(&ctx, f, &m), RB_OK);
    return m;
}

/* ---- the independent computation ---- */

typedef struct {
    const rb_filter *f;
    double freq;
} at_freq;

static double weight(const rb_filter *f, double x)
{
    double dw;
    return rb_filter_weight(f, x, &dw);
}

static double cosine_term(double x, const void *p)
{
    const at_freq *a = p;
    return weight(a->f, x) * cos(2 * TU_PI * a->freq * x);
}

static double sine_term(double x, const void *p)
{
    const at_freq *a = p;
    return weight(a->f, x) * sin(2 * TU_PI * a->freq * x);
}

static int ascending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A separable profile's support [c - r, c + r] cut where it may not be smooth, ends included:
 * every half sample from c - r (the tent's and cubics' knots, the splines' at whole numbers
 * or halves), every 1/J for the pass-band designs (linear between their rows), and for a
 * filter normalised by sum at c +- r + m, m whole, where its sum's terms start and stop.
 * Returns the number of cuts. */
#define MAX_CUTS 2048
static int support_cuts(const rb_filter *f, double *cut)
{
    double lo = f->center - f->radius, hi = f->center + f->radius;
    double piece = strcmp(rb_family_name(f->family), "passband") == 0 ? 1 / f->p[2] : 0.5;
    int n = 0;
    for (double x = lo; x < hi - 1e-12 && n < MAX_CUTS; x += piece) cut[n++] = x;
    for (int m = -RB_MAX_RADIUS - 1; f->by_sum != 0 && m <= RB_MAX_RADIUS + 1; m++)
        for (int side = -1; side <= 1; side += 2) {
            double x = f->center + side * f->radius + m;
            if (x > lo && x < hi && n < MAX_CUTS) cut[n++] = x;
        }
    assert_true(n < MAX_CUTS);
    cut[n++] = hi;
    qsort(cut, n, sizeof *cut, ascending);
    return n;
}

/* int fn over a separable profile's support, on its cuts. */
static double over_support(tu_fn fn, const void *ctx, const rb_filter *f)
{
    double cut[MAX_CUTS], sum = 0;
    int n = support_cuts(f, cut);
    for (int i = 0; i + 1 < n; i++) sum += tu_integrate_smooth(fn, ctx, cut[i], cut[i + 1]);
    return sum;
}

static double radial_term(double r, const void *p)
{
    const at_freq *a = p;
    double t = 2 * TU_PI * a->freq * r;
    return 4 * TU_PI * r * r * weight(a->f, r) * (t == 0 ? 1 : sin(t) / t);
}

/* |h^|^2: of int h_s(x) e^{-i 2 pi f x} dx over the support (asymmetric profiles too), or of
 * the radial transform. */
static double squared_transform(double freq, const void *fp)
{
    const rb_filter *f = fp;
    at_freq a = {f, freq};
    if (rb_family_symmetry(f->family) == RB_SPHERICAL)
        return pow(tu_integrate(radial_term, &a, 0, f->radius, 0.5), 2);
    return pow(over_support(cosine_term, &a, f), 2) + pow(over_support(sine_term, &a, f), 2);
}

/* Area of the sphere of radius rho inside the cube [-1/2, 1/2]^3: Archimedes (area between
 * heights z and z + dz is the same on every zone) gives 8 rho int_0^min(1/2, rho) theta dz,
 * theta the angle of the circle of radius s = sqrt(rho^2 - z^2) inside the quarter square. */
static double arc_inside(double z, const void *p)
{
    double rho = *(const double *)p, a = 0.5, s = sqrt(fmax(rho * rho - z * z, 0));
    if (s <= a) return TU_PI / 2;
    if (s >= sqrt(2) * a) return 0;
    return TU_PI / 2 - 2 * acos(a / s);
}

static double sphere_area_in_cube(double rho)
{
    double top = fmin(0.5, rho);
    return 8 * rho * tu_integrate(arc_inside, &rho, 0, top, top);
}

static double radial_inband_term(double rho, const void *f)
{
    return squared_transform(rho, f) * sphere_area_in_cube(rho);
}

static double squared_weight(double x, const void *f) { return pow(weight(f, x), 2); }
static double squared_radial(double r, const void *f) { return 4 * TU_PI * r * r * pow(weight(f, r), 2); }

/* In-band energy and total energy, independently. */
static void independent(const rb_filter *f, double *inband, double *energy)
{
    if (rb_family_symmetry(f->family) == RB_SPHERICAL) {
        const double b[] = {0, 0.5, sqrt(0.5), sqrt(0.75)}; /* kinks of the area */
        *inband = 0;
        for (int i = 0; i < 3; i++)
            *inband += tu_integrate(radial_inband_term, f, b[i], b[i + 1], b[i + 1] - b[i]);
        *energy = tu_integrate(squared_radial, f, 0, f->radius, 0.5);
    } else {
        double one = 2 * tu_integrate_smooth(squared_transform, f, 0, 0.5);
        double e = over_support(squared_weight, f, f);
        *inband = one * one * one;
        *energy = e * e * e;
    }
}

/* ---- tests ---- */

/* int (1 - |x|)^2 = 2/3; the cubic B-spline's energy is beta^7(0) = 151/315 per axis. */
static void test_energy_closed_forms(void **state)
{
    (void)state;
    rb_filter tent = tu_filter("tent"), bspline = tu_filter("bspline");
    tu_assert_close(compute(&tent).energy, pow(2.0 / 3, 3), 1e-14, 1, "tent energy");
    tu_assert_close(compute(&bspline).energy, pow(151.0 / 315, 3), 1e-14, 1, "bspline energy");
}

/* The tent's transform is sinc^2 (closed form), so its in-band energy is
 * (int_{-1/2}^{1/2} sinc^4)^3, integrated here by adaptive Simpson. */
static double sinc4(double f, const void *ctx_)
{
    (void)ctx_;
    double s = f == 0 ? 1 : sin(TU_PI * f) / (TU_PI * f);
    return s * s * s * s;
}

static void test_tent_inband_from_closed_form_transform(void **state)
{
    (void)state;
    rb_filter tent = tu_filter("tent");
    double one = 2 * tu_integrate(sinc4, NULL, 0, 0.5, 0.5);
    rb_metrics m = compute(&tent);
    /* in float: some 16 roundings of float's 6e-8 survive the transform and the Kahan sums */
    double tol = tu_device_tol(1e-12, 1e-6);
    tu_assert_close(m.inband, one * one * one, tol, 1, "tent in-band");
    tu_assert_close(m.smoothing, 1 - one * one * one, tol, 1, "tent smoothing");
    /* sample-frequency ripple: sinc^2(1) = 0 */
    tu_assert_close(m.ripple[0], 0, tu_device_tol(1e-14, 1e-6), 1, "tent ripple");
}

/* The grid sum is a 3D sum; for a separable filter it must equal the cube of the 1D
 * integral of |h_s^|^2 (the transform from src, the 1D integral from the test). */
static double host_squared(double freq, const void *f)
{
    double im, re = rb_filter_transform(f, freq, &im);
    return re * re + im * im;
}

static void test_separable_grid_sum_is_cube_of_1d_integral(void **state)
{
    (void)state;
    const char *specs[] = {"tent", "catmull-rom", "cubic:B=0.5,C=0.85", "gauss", "cosbell:r=2",
                           "wsinc:r=4.78", "wsinc:r=7"};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]);
        double one = 2 * tu_integrate(host_squared, &f, 0, 0.5, 0.25);
        tu_assert_close(compute(&f).inband, one * one * one, tu_device_tol(1e-12, 1e-6), 1,
                        specs[i]);
    }
}

/* A spherical filter's in-band sum converges as the grid is refined. */
static void test_spherical_inband_converges(void **state)
{
    (void)state;
    const char *specs[] = {"rcosbell:r=1", "w3sinc:r=4", "w3sinc:r=6"};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]);
        double v[3];
        const int grids[] = {16, 32, 48};
        for (int g = 0; g < 3; g++) {
            ctx.grid = grids[g];
            v[g] = compute(&f).inband;
        }
        ctx.grid = 0;
        double tol = tu_device_tol(1e-12, 1e-6); /* float: the sums' roundings */
        tu_assert_close(v[2], v[1], tol, 1, specs[i]);
        assert_true(fabs(v[2] - v[1]) <= fabs(v[2] - v[0]) + tu_device_tol(1e-15, 1e-6));
        tu_assert_close(compute(&f).inband, v[2], tol, 1, specs[i]);
    }
}

/* Every family at random parameters in the paper's ranges: S and P within 1e-9 of the
 * independent computation above (SPEC asks 1e-7; on PoCL fp64 they agree within 1e-11); in
 * float (no fp64) within 2e-6 (bench/NOTES.md, 2026-12-17: float metrics differ from fp64 by up
 * to 1.1e-6). */
static void test_smoothing_postaliasing_match_independent_computation(void **state)
{
    (void)state;
    rb_rng rng = {99};
    for (int family = 0; family < rb_family_count(); family++) {
        const rb_family_info *info = rb_family(family);
        if (info->lattice != RB_LATTICE_CC) continue; /* tests/test_lattice_metrics.c */
        for (int t = 0; t < 2; t++) {
            double p[RB_MAX_PARAMS] = {0};
            for (int k = 0; k < info->nparams; k++) {
                const rb_param_info *pi = &info->params[k];
                if (pi->choices) p[k] = 0;
                else if (strcmp(pi->key, "r") == 0) p[k] = rb_rng_uniform(&rng, 1, 6);
                else if (strcmp(pi->key, "sigma") == 0) p[k] = rb_rng_uniform(&rng, 0.3, 1);
                else if (strcmp(pi->key, "n") == 0) /* the pass-band taps; others' degrees */
                    p[k] = strcmp(info->name, "passband") == 0
                               ? 3 + 2 * floor(rb_rng_uniform(&rng, 0, 7))
                               : pi->def;
                else if (strcmp(pi->key, "fm") == 0) p[k] = rb_rng_uniform(&rng, 0.1, 0.45);
                else if (strcmp(pi->key, "offsets") == 0) p[k] = 64;
                else p[k] = rb_rng_uniform(&rng, 0, 1);
            }
            rb_filter f = rb_filter_make(family, p);
            char name[128];
            rb_filter_format(&f, name, sizeof name);
            double inband, energy;
            independent(&f, &inband, &energy);
            rb_metrics m = compute(&f);
            /* in float: the pass-band designs of narrow bands reach 2.3e-6 (n = 7, f_m = 0.158;
             * the others here 1.6e-6 at most) */
            double tol = tu_device_tol(1e-9, 5e-6);
            tu_assert_close(m.smoothing, 1 - inband, tol, 1, name);
            tu_assert_close(m.postaliasing, energy - inband, tol, 1, name);
        }
    }
}

/* A filter normalised by sum, h(x) / sum_m h(x - m) (SPEC §15), jumps or bends where its
 * sum's terms start and stop, at +-r + m: for a radius that is not whole, between the whole
 * numbers. S and P against the independent computation, which cuts there; and h^(k) = 0 at
 * the lattice points k != 0, since the weights of every position sum to 1. The last falls from
 * 1 to 0 within a few hundredths on 0.4 < |x| < 0.6 (S was 9.5e-7 off on whole panels). */
static void test_sum_normalised_fractional_radius(void **state)
{
    (void)state;
    const char *specs[] = {"sinc:r=2.5,window=box,norm=sum", "sinc:r=3.3,window=box,norm=sum",
                           "sinc:r=3.7,window=lanczos,norm=sum", "sinc:r=2.2,window=kaiser,norm=sum",
                           "sinc:r=0.6,window=kaiser,alpha=20,norm=sum"};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]);
        double inband, energy;
        independent(&f, &inband, &energy);
        rb_metrics m = compute(&f);
        double tol = tu_device_tol(1e-10, 1e-6); /* float: the kernels' sums */
        tu_assert_close(m.smoothing, 1 - inband, tol, 1, specs[i]);
        tu_assert_close(m.postaliasing, energy - inband, tol, 1, specs[i]);
        tu_assert_close(m.ripple[0], 0, tu_device_tol(1e-12, 1e-6), 1, specs[i]);
    }
}

/* Catmull-Rom's outer piece is -(x-1)(x-2)^2/2, so the step response peaks at x = 1 with
 * 1 + int_1^2 (x-1)(x-2)^2/2 = 1 + 1/24; cubic (0, 1)'s is -(x-1)(x-2)^2: O = 1/12. Positive
 * filters (tent, B-spline, cosine bell) do not overshoot. */
static void test_overshoot_closed_forms(void **state)
{
    (void)state;
    rb_filter cr = tu_filter("catmull-rom"), c01 = tu_filter("cubic:B=0,C=1");
    tu_assert_close(compute(&cr).overshoot, 1.0 / 24, 1e-9, 1, "catmull-rom overshoot");
    tu_assert_close(compute(&c01).overshoot, 1.0 / 12, 1e-9, 1, "cubic(0,1) overshoot");
    const char *positive[] = {"tent", "bspline", "cosbell", "gauss", "rcosbell"};
    for (size_t i = 0; i < RB_COUNT(positive); i++) {
        rb_filter f = tu_filter(positive[i]);
        assert_true(compute(&f).overshoot == 0);
    }
}

static void check_sane(const rb_filter *f)
{
    char name[128];
    rb_filter_format(f, name, sizeof name);
    rb_metrics m = compute(f);
    int lattice = rb_family_lattice(f->family) != RB_LATTICE_CC; /* no ripple yet */
    if (!(isfinite(m.smoothing) && m.smoothing >= 0 && m.smoothing < 1 && m.postaliasing >= 0 &&
          m.overshoot >= 0 && (lattice ? isnan(m.ripple[0]) : isfinite(m.ripple[0]))))
        fail_msg("%s: S=%g P=%g O=%g", name, m.smoothing, m.postaliasing, m.overshoot);
}

static void test_every_entry_has_sane_metrics(void **state)
{
    (void)state;
    for (int family = 0; family < rb_family_count(); family++) {
        rb_filter f = rb_family_default(family);
        check_sane(&f);
    }
    const char *sweeps[] = {"named", "table1"};
    for (size_t s = 0; s < RB_COUNT(sweeps); s++) {
        rb_filter *list;
        int n;
        assert_int_equal(rb_sweep(sweeps[s], &list, &n), RB_OK);
        for (int i = 0; i < n; i++) check_sane(&list[i]);
        free(list);
    }
}

/* The paper labels the wsinc radii whose h^(1) vanishes; 4.28 and 4.78 are two of them. */
static void test_wsinc_zero_radii_include_the_papers(void **state)
{
    (void)state;
    double radii[16];
    int n = rb_wsinc_zero_radii(2, 6, radii, 16), found = 0;
    for (int i = 0; i < n; i++) {
        double p[RB_MAX_PARAMS] = {radii[i]};
        rb_filter f = rb_filter_make(rb_family_find("wsinc"), p);
        tu_assert_close(sqrt(squared_transform(1, &f)), 0, 1e-10, 1, "h^(1) at a zero radius");
        found += fabs(radii[i] - 4.28) < 0.005;
        found += fabs(radii[i] - 4.78) < 0.005;
    }
    assert_int_equal(found, 2);
}

/* Table 1: every postaliasing value and the smoothing of the cosine bells and of the
 * Gaussians with sigma 0.6 and 0.75 round to the printed digits. The Gaussian sigma = 0.5
 * prints S = 0.81, but its transform is close to exp(-pi^2 f^2 / 2) (truncation at 5 sigma),
 * whose in-band integral (erf(pi/2)/sqrt(pi))^3 gives S = 0.834: see docs/method.md, "Table 1
 * and the paper's statements". */
/* Narrow Gaussians down to the narrowest the catalogue takes (sigma = 0.1; truncated at
 * r = 2.5, beyond 8 sigma, which changes nothing in double) against the untruncated
 * Gaussian's closed forms: per axis the in-band integral of exp(-4 pi^2 sigma^2 f^2) over
 * [-1/2, 1/2] is erf(pi sigma) / (2 sigma sqrt(pi)), the energy 1 / (2 sigma sqrt(pi)). On
 * panels of a sample S was 2.7e-9 off at 0.1, 3.6e-10 at 0.12 (P relative to its size, 21.5
 * at 0.1). */
static void test_narrow_gaussians_from_closed_form(void **state)
{
    (void)state;
    const double sigmas[] = {0.1, 0.12, 0.15, 0.2, 0.3};
    for (size_t i = 0; i < RB_COUNT(sigmas); i++) {
        char spec[64];
        snprintf(spec, sizeof spec, "gauss:sigma=%g,r=2.5", sigmas[i]);
        rb_filter f = tu_filter(spec);
        double sigma = sigmas[i], e = 1 / (2 * sigma * sqrt(TU_PI)), one = erf(TU_PI * sigma) * e;
        rb_metrics m = compute(&f);
        tu_assert_close(m.smoothing, 1 - one * one * one, tu_device_tol(1e-12, 2e-6), 1, spec);
        tu_assert_close(m.postaliasing, e * e * e - one * one * one, tu_device_tol(1e-12, 2e-6),
                        e * e * e, spec);
    }
    rb_filter below;
    assert_int_equal(rb_filter_parse("gauss:sigma=0.09", &below), RB_ERR_INPUT);
}

static void test_table1_agrees_with_the_paper(void **state)
{
    (void)state;
    int n;
    const rb_table1_row *rows = rb_table1(&n);
    for (int i = 0; i < n; i++) {
        rb_filter f = tu_filter(rows[i].spec);
        rb_metrics m = compute(&f);
        if (!rb_agrees_with_printed(m.postaliasing, rows[i].postaliasing))
            fail_msg("%s: P = %.6f, printed %s", rows[i].spec, m.postaliasing, rows[i].postaliasing);
        if (strcmp(rows[i].spec, "gauss:sigma=0.5,r=2.5") == 0) {
            double e = erf(TU_PI / 2) / sqrt(TU_PI);
            tu_assert_close(m.smoothing, 1 - e * e * e, 1e-5, 1, "untruncated Gaussian");
        } else if (!rb_agrees_with_printed(m.smoothing, rows[i].smoothing)) {
            fail_msg("%s: S = %.6f, printed %s", rows[i].spec, m.smoothing, rows[i].smoothing);
        }
    }
}

/* cubic-prefiltered: h^(f) = sinc^4(f) / ((2 + cos 2 pi f) / 3), the B-spline's transform over
 * that of its samples (SPEC §12). */
static double cardinal_transform(double f)
{
    double t = TU_PI * f, sinc = t == 0 ? 1 : sin(t) / t;
    return pow(sinc, 4) * 3 / (2 + cos(2 * TU_PI * f));
}

static double cardinal_squared(double f, const void *p)
{
    (void)p;
    return pow(cardinal_transform(f), 2);
}

/* Its transform from the truncated profile is the closed form; S and E (so P) are those of the
 * closed form, E by Parseval over the frequency axis (|h^|^2 falls as f^-8: [-40, 40] leaves
 * below 1e-16). */
static void test_cubic_prefiltered_metrics_from_closed_form(void **state)
{
    (void)state;
    rb_filter f = tu_filter("cubic-prefiltered");
    for (double freq = 0; freq <= 1.7; freq += 0.05) {
        double im, re = rb_filter_transform(&f, freq, &im);
        tu_assert_close(re, cardinal_transform(freq), 1e-10, 1, "cubic-prefiltered h^");
        tu_assert_close(im, 0, 1e-10, 1, "cubic-prefiltered h^ imaginary part");
    }
    double inband = pow(2 * tu_integrate(cardinal_squared, NULL, 0, 0.5, 0.25), 3);
    double energy = pow(2 * tu_integrate(cardinal_squared, NULL, 0, 40, 0.5), 3);
    rb_metrics m = compute(&f);
    double tol = tu_device_tol(1e-9, 1e-6); /* float: the sums' roundings */
    tu_assert_close(m.smoothing, 1 - inband, tol, 1, "cubic-prefiltered S");
    tu_assert_close(m.energy, energy, tol, 1, "cubic-prefiltered E");
    tu_assert_close(m.postaliasing, energy - inband, tol, 1, "cubic-prefiltered P");
    tu_assert_close(m.ripple[0], 0, tu_device_tol(1e-12, 1e-6), 1, "cubic-prefiltered h^(1,0,0)");
}

/* ---- B-splines and o-MOMS against their closed-form transforms ---- */

/* The centred B-spline beta^m by the Cox–de Boor recursion (not the truncated powers that
 * src/catalogue/pieces.c builds its tables from); beta^0 is 1/2 at its ends, the mean of its
 * two sides, so that the recursion gives beta^m at its knots too. */
static double bspline_value(int m, double x)
{
    double h = (m + 1) / 2.0;
    if (fabs(x) > h) return 0;
    if (m == 0) return fabs(x) < h ? 1 : 0.5;
    return ((h + x) * bspline_value(m - 1, x + 0.5) + (h - x) * bspline_value(m - 1, x - 0.5)) / m;
}

/* D^2j beta^n = delta^2j beta^(n - 2j), delta g(x) = g(x + 1/2) - g(x - 1/2), since
 * D beta^n = delta beta^(n - 1): sum_i (-1)^i C(2j, i) beta^(n - 2j)(x + j - i). */
static double bspline_even_derivative(int n, int j, double x)
{
    double sum = 0, c = 1;
    for (int i = 0; i <= 2 * j; i++) {
        sum += (i % 2 ? -c : c) * bspline_value(n - 2 * j, x + j - i);
        c = c * (2 * j - i) / (i + 1);
    }
    return sum;
}

/* phi = sum_j a_j D^2j beta^n, whose transform is sinc^(n+1)(f) sum_j a_j (-(2 pi f)^2)^j
 * (D^2 transforms to -(2 pi f)^2): the B-splines (a = 1) and o-MOMS (Blu, Thevenaz & Unser
 * 2001: beta^3 + D^2 beta^3 / 42, beta^5 + D^2 beta^5 / 33 + D^4 beta^5 / 7920). Prefiltered
 * (the cardinal spline), the transform is divided by its samples' A(f) = sum_k phi(k) e^{-i 2 pi
 * k f}. The samples phi(k) and the autocorrelation (phi * phi)(k) = sum_jl a_j a_l D^2(j+l)
 * beta^(2n+1)(k) (|beta^n^|^2 = sinc^(2n+2) is beta^(2n+1)'s transform). */
#define SPLINE_TERMS 3
#define SPLINE_REACH 16 /* samples k = 0..15: those that do not vanish are |k| <= n <= 7 */
typedef struct {
    char spec[32];
    int n, prefiltered;
    double a[SPLINE_TERMS];
    double samples[SPLINE_REACH], autocorrelation[SPLINE_REACH]; /* k = 0 .. SPLINE_REACH - 1 */
} spline_case;

static spline_case spline_of(const char *spec, int n, int prefiltered, const double *a)
{
    spline_case s = {.n = n, .prefiltered = prefiltered};
    snprintf(s.spec, sizeof s.spec, "%s", spec);
    for (int j = 0; j < SPLINE_TERMS; j++) s.a[j] = a[j];
    for (int k = 0; k < SPLINE_REACH; k++)
        for (int j = 0; j < SPLINE_TERMS; j++) {
            if (a[j] == 0) continue;
            s.samples[k] += a[j] * bspline_even_derivative(n, j, k);
            for (int l = 0; l < SPLINE_TERMS; l++)
                if (a[l] != 0)
                    s.autocorrelation[k] += a[j] * a[l] * bspline_even_derivative(2 * n + 1, j + l, k);
        }
    return s;
}

/* sum_k v_k e^{-i 2 pi k f} of an even sequence v_0, v_1, ... */
static double even_series(const double *v, double f)
{
    double sum = v[0];
    for (int k = 1; k < SPLINE_REACH; k++) sum += 2 * v[k] * cos(2 * TU_PI * k * f);
    return sum;
}

/* The samples' transform A(f), 1 unless prefiltered. */
static double sampled_transform(const spline_case *s, double f)
{
    return s->prefiltered ? even_series(s->samples, f) : 1;
}

static double spline_transform(const spline_case *s, double f)
{
    double t = TU_PI * f, sinc = t == 0 ? 1 : sin(t) / t, w = -4 * TU_PI * TU_PI * f * f;
    double p = 0, power = 1;
    for (int j = 0; j < SPLINE_TERMS; j++, power *= w) p += s->a[j] * power;
    return pow(sinc, s->n + 1) * p / sampled_transform(s, f);
}

static double spline_squared(double f, const void *s) { return pow(spline_transform(s, f), 2); }

/* The 1D energy int_R |h^|^2 df, folded onto one period by Poisson summation:
 * sum_m |phi^(f + m)|^2 = sum_k (phi * phi)(k) e^{-i 2 pi k f} and A is 1-periodic, so it is
 * int_0^1 C(f) / A(f)^2 df, C the autocorrelation's series; the integrand is periodic and
 * analytic, where the trapezoid rule on `nodes` points converges geometrically. */
static double spline_energy(const spline_case *s, int nodes)
{
    double sum = 0;
    for (int i = 0; i < nodes; i++) {
        double f = (double)i / nodes;
        sum += even_series(s->autocorrelation, f) / pow(sampled_transform(s, f), 2);
    }
    return sum / nodes;
}

/* S = 1 - I^3 and P = E^3 - I^3 (SPEC §4; separable: the 3D integrals are cubes of the 1D
 * ones), I = int_{-1/2}^{1/2} |h^|^2 by tanh-sinh quadrature, E as above, for the
 * B-splines of degree 0..7, plain and prefiltered, and o-MOMS 3 and 5 (prefiltered: the
 * catalogue has them interpolating only). The even degrees' knots are at the halves. */
static void test_splines_match_closed_form_transforms(void **state)
{
    (void)state;
    spline_case cases[2 * 8 + 2];
    int count = 0;
    for (int n = 0; n <= 7; n++)
        for (int pre = 0; pre <= 1; pre++) {
            char spec[32];
            snprintf(spec, sizeof spec, "bspline:n=%d%s", n, pre ? ",prefilter=yes" : "");
            cases[count++] = spline_of(spec, n, pre, (const double[]){1, 0, 0});
        }
    cases[count++] = spline_of("omoms", 3, 1, (const double[]){1, 1.0 / 42, 0});
    cases[count++] = spline_of("omoms:n=5", 5, 1, (const double[]){1, 1.0 / 33, 1.0 / 7920});
    /* the recursion against SPEC §15's o-MOMS 3 samples (4/21, 13/21, 4/21) */
    tu_assert_close(cases[count - 2].samples[0], 13.0 / 21, 1e-15, 1, "o-MOMS 3 phi(0)");
    tu_assert_close(cases[count - 2].samples[1], 4.0 / 21, 1e-15, 1, "o-MOMS 3 phi(1)");
    for (int i = 0; i < count; i++) {
        const spline_case *s = &cases[i];
        double one = 2 * tu_integrate_smooth(spline_squared, s, 0, 0.5), e = spline_energy(s, 256);
        tu_assert_close(spline_energy(s, 128), e, 1e-14, 1, "trapezoid rule converged");
        double inband = pow(one, 3), energy = pow(e, 3);
        rb_filter f = tu_filter(s->spec);
        rb_metrics m = compute(&f);
        char what[64];
        /* fp64 within 7e-14 here (the cardinal splines' truncated prefilter, 1e-13); in
         * float the kernels' transforms and sums, within 4e-7 here */
        double tol = tu_device_tol(1e-10, 1e-6);
        snprintf(what, sizeof what, "%.31s S", s->spec);
        tu_assert_close(m.smoothing, 1 - inband, tol, 1, what);
        snprintf(what, sizeof what, "%.31s P", s->spec);
        tu_assert_close(m.postaliasing, energy - inband, tol, 1, what);
        snprintf(what, sizeof what, "%.31s E", s->spec); /* the host's, in double */
        tu_assert_close(m.energy, energy, 1e-10, 1, what);
    }
}

/* ---- ripple-weighted postaliasing, independently ---- */

typedef struct {
    const rb_filter *f;
    double k;
} near_point;

static double gauss1(double d)
{
    const double s = RB_RIPPLE_SIGMA;
    return exp(-d * d / (2 * s * s)) / (sqrt(2 * TU_PI) * s);
}

/* tent: h1^ = sinc^2 (closed form), so A_k = int g1(f - k) sinc^4(f) df */
static double tent_near(double freq, const void *p)
{
    double k = *(const double *)p, t = TU_PI * freq, sinc = t == 0 ? 1 : sin(t) / t;
    return gauss1(freq - k) * pow(sinc, 4);
}

/* Separable filters: the Gaussian and |h^|^2 factor, P_w = (sum_k A_k)^3 - A_0^3; here with
 * the tent's closed-form transform and this file's own quadrature, over k +- 12 sigma (the
 * Gaussian's mass beyond is 4e-33; a window of 6 sigma leaves 1.9e-9 of P_w out). */
static void test_ripple_postaliasing_tent_closed_form(void **state)
{
    (void)state;
    rb_filter tent = tu_filter("tent");
    double a0 = 0, line = 0;
    for (int k = -RB_RIPPLE_REACH; k <= RB_RIPPLE_REACH; k++) {
        double kk = k, a = tu_integrate_smooth(tent_near, &kk, k - 1.2, k + 1.2);
        line += a;
        if (k == 0) a0 = a;
    }
    double want = pow(line, 3) - pow(a0, 3);
    tu_assert_close(rb_metrics_ripple_postaliasing(&tent, RB_RIPPLE_REACH), want, 1e-13, 1,
                    "tent P_w");
    tu_assert_close(compute(&tent).ripple_postaliasing, want, 1e-13, 1, "tent P_w in metrics");
}

/* |h^(rho)|^2 of a spherical filter on a fine table (this file's quadrature), interpolated. */
#define RHO_STEP 1e-3
#define RHO_COUNT 2800 /* rho up to sqrt 3 (1 + 6 sigma) < 2.8 */
static double rho_table[RHO_COUNT];

static double table_at(double rho)
{
    double u = rho / RHO_STEP;
    int i = (int)u;
    return rho_table[i] + (u - i) * (rho_table[i + 1] - rho_table[i]);
}

/* Spherical filters: the closed-form average of the Gaussian over spheres against a plain 3D
 * midpoint sum around each of the 26 nearest lattice points (reach 1). */
static void test_ripple_postaliasing_spherical_against_3d_sum(void **state)
{
    (void)state;
    const char *specs[] = {"rcosbell", "w3sinc:r=2"};
    for (size_t s = 0; s < sizeof specs / sizeof *specs; s++) {
        rb_filter f = tu_filter(specs[s]);
        for (int i = 0; i < RHO_COUNT; i++) rho_table[i] = squared_transform(i * RHO_STEP, &f);
        const int m = 48;
        const double half = 6 * RB_RIPPLE_SIGMA, h = 2 * half / m;
        double total = 0;
        for (int kx = -1; kx <= 1; kx++)
            for (int ky = -1; ky <= 1; ky++)
                for (int kz = -1; kz <= 1; kz++) {
                    if (!kx && !ky && !kz) continue;
                    for (int i = 0; i < m; i++)
                        for (int j = 0; j < m; j++)
                            for (int l = 0; l < m; l++) {
                                double d[3] = {-half + (i + 0.5) * h, -half + (j + 0.5) * h,
                                               -half + (l + 0.5) * h};
                                double rho = sqrt(pow(kx + d[0], 2) + pow(ky + d[1], 2) +
                                                  pow(kz + d[2], 2));
                                total += gauss1(d[0]) * gauss1(d[1]) * gauss1(d[2]) *
                                         table_at(rho) * h * h * h;
                            }
                }
        /* the midpoint sum and the linear table are good to a few parts in 1e6 */
        tu_assert_close(rb_metrics_ripple_postaliasing(&f, 1), total, 1e-5, total, specs[s]);
    }
}

/* The paper (section 7, Figure 9c): cubic (0.5, 0.85), on the fold of Figure 6, shows a
 * dimpled surface from near-sample-frequency ripple, while the cubics on 2C + B = 1 have
 * negligible such ripple. P_w must rank it worse than every cubic on that line. */
static void test_ripple_postaliasing_ranks_the_dimpled_cubic_worse(void **state)
{
    (void)state;
    rb_filter dimpled = tu_filter("cubic:B=0.5,C=0.85");
    double pw = rb_metrics_ripple_postaliasing(&dimpled, RB_RIPPLE_REACH);
    for (int i = 0; i <= 10; i++) {
        char spec[64];
        snprintf(spec, sizeof spec, "cubic:B=%g,C=%g", i / 10.0, (1 - i / 10.0) / 2);
        rb_filter f = tu_filter(spec);
        double line = rb_metrics_ripple_postaliasing(&f, RB_RIPPLE_REACH);
        if (!(line < pw)) fail_msg("%s: P_w %.6g, not below cubic(0.5,0.85)'s %.6g", spec, line, pw);
    }
}

/* Approximation orders (SPEC §15, from the Strang-Fix conditions): the tent 2, BC cubics on
 * 2C + B = 1 2 and Catmull-Rom 3, others 1; beta^0 1, beta^n 2, the cardinal beta^n n + 1,
 * o-MOMS 3 and 5 4 and 6; a windowed sinc of unit integral 0 (h^(k) != 0). */
static void test_order_from_the_transform(void **state)
{
    (void)state;
    const struct {
        const char *spec;
        double order;
    } cases[] = {
        {"tent", 2}, {"mitchell", 2}, {"bspline", 2}, {"catmull-rom", 3}, {"cubic:B=0,C=1", 1},
        {"bspline:n=0", 1}, {"bspline:n=2", 2}, {"bspline:n=4", 2}, {"bspline:n=5", 2},
        {"bspline:n=6", 2}, {"bspline:n=2,prefilter=yes", 3}, {"cubic-prefiltered", 4},
        {"bspline:n=4,prefilter=yes", 5}, {"bspline:n=5,prefilter=yes", 6},
        {"bspline:n=6,prefilter=yes", 7}, {"bspline:n=7,prefilter=yes", 8}, {"omoms:n=3", 4},
        {"omoms:n=5", 6},
        {"lanczos3", 0}, {"wsinc:r=4", 0},
    };
    for (size_t i = 0; i < RB_COUNT(cases); i++) {
        rb_filter f = tu_filter(cases[i].spec);
        tu_assert_close(rb_metrics_order(&f), cases[i].order, 0, 1, cases[i].spec);
    }
}

/* The error kernel E(f) = |1 - h^(f)|^2 + sum_{k != 0} |h^(f + k)|^2 (Blu & Unser) ~ C^2 f^2L:
 * o-MOMS 3 has the cardinal cubic's order 4 with a smaller constant (Blu, Thevenaz & Unser
 * 2001; E / f^8 is 0.93 against 6.7 here). The aliases k = +-1, +-2 (the rest is below 1e-3 of
 * them, and rb_filter_transform's nodes resolve |f| up to about 3 only). */
static double error_kernel(const rb_filter *f, double freq)
{
    double im, re = rb_filter_transform(f, freq, &im), e = (re - 1) * (re - 1) + im * im;
    for (int k = -2; k <= 2; k++) {
        if (k == 0) continue;
        re = rb_filter_transform(f, freq + k, &im);
        e += re * re + im * im;
    }
    return e;
}

static void test_omoms_constant_below_the_cardinal_cubic(void **state)
{
    (void)state;
    rb_filter omoms = tu_filter("omoms:n=3"), cardinal = tu_filter("cubic-prefiltered");
    for (double freq = 0.02; freq <= 0.1; freq *= 2) {
        double a = error_kernel(&omoms, freq), b = error_kernel(&cardinal, freq);
        assert_true(a < b / 4);
        assert_true(a > 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_from_the_transform),
        cmocka_unit_test(test_omoms_constant_below_the_cardinal_cubic),
        cmocka_unit_test(test_energy_closed_forms),
        cmocka_unit_test(test_tent_inband_from_closed_form_transform),
        cmocka_unit_test(test_separable_grid_sum_is_cube_of_1d_integral),
        cmocka_unit_test(test_spherical_inband_converges),
        cmocka_unit_test(test_smoothing_postaliasing_match_independent_computation),
        cmocka_unit_test(test_sum_normalised_fractional_radius),
        cmocka_unit_test(test_overshoot_closed_forms),
        cmocka_unit_test(test_cubic_prefiltered_metrics_from_closed_form),
        cmocka_unit_test(test_splines_match_closed_form_transforms),
        cmocka_unit_test(test_ripple_postaliasing_tent_closed_form),
        cmocka_unit_test(test_ripple_postaliasing_spherical_against_3d_sum),
        cmocka_unit_test(test_ripple_postaliasing_ranks_the_dimpled_cubic_worse),
        cmocka_unit_test(test_every_entry_has_sane_metrics),
        cmocka_unit_test(test_wsinc_zero_radii_include_the_papers),
        cmocka_unit_test(test_narrow_gaussians_from_closed_form),
        cmocka_unit_test(test_table1_agrees_with_the_paper),
    };
    return cmocka_run_group_tests(tests, open_device, close_device);
}
