/* Metrics (paper §5, SPEC §4) against mathematics: closed-form energies, transforms and
 * overshoots, and an independent computation of S and P written here with its own
 * quadrature (adaptive Simpson), nothing shared with src/metrics.c but the filter itself. */
#include "testutil.h"

#include "common.h"
#include "filters.h"
#include "metrics.h"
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
    rb_metrics_release(&ctx);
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

/* A separable profile's support [c - r, c + r], cut where it is smooth. */
static void support(const rb_filter *f, double *lo, double *hi, double *piece)
{
    *lo = f->center - f->radius, *hi = f->center + f->radius;
    *piece = fmin(0.5, rb_filter_panel(f));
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
    double lo, hi, piece;
    support(f, &lo, &hi, &piece);
    return pow(tu_integrate(cosine_term, &a, lo, hi, piece), 2) +
           pow(tu_integrate(sine_term, &a, lo, hi, piece), 2);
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
        double lo, hi, piece;
        support(f, &lo, &hi, &piece);
        double one = 2 * tu_integrate(squared_transform, f, 0, 0.5, 0.25);
        double e = tu_integrate(squared_weight, f, lo, hi, piece);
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
    tu_assert_close(m.inband, one * one * one, 1e-12, 1, "tent in-band");
    tu_assert_close(m.smoothing, 1 - one * one * one, 1e-12, 1, "tent smoothing");
    /* sample-frequency ripple: sinc^2(1) = 0 */
    tu_assert_close(m.ripple[0], 0, 1e-14, 1, "tent ripple");
}

/* The grid sum is a 3D sum; for a separable filter it must equal the cube of the 1D
 * integral of |h_s^|^2 (the transform from src, the 1D integral from the test). */
static double host_squared(double freq, const void *f)
{
    double im, re = rb_metrics_transform(f, freq, &im);
    return re * re + im * im;
}

static void test_separable_grid_sum_is_cube_of_1d_integral(void **state)
{
    (void)state;
    assert_true(tu_cl.fp64); /* the 1e-12 claim is for fp64 devices; PoCL has it */
    const char *specs[] = {"tent", "catmull-rom", "cubic:B=0.5,C=0.85", "gauss", "cosbell:r=2",
                           "wsinc:r=4.78", "wsinc:r=7"};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]);
        double one = 2 * tu_integrate(host_squared, &f, 0, 0.5, 0.25);
        tu_assert_close(compute(&f).inband, one * one * one, 1e-12, 1, specs[i]);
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
        tu_assert_close(v[2], v[1], 1e-12, 1, specs[i]);
        assert_true(fabs(v[2] - v[1]) <= fabs(v[2] - v[0]) + 1e-15);
        tu_assert_close(compute(&f).inband, v[2], 1e-12, 1, specs[i]);
    }
}

/* Every family at random parameters in the paper's ranges: S and P within 1e-9 of the
 * independent computation above (SPEC asks 1e-7; on PoCL fp64 they agree within 1e-11). */
static void test_smoothing_postaliasing_match_independent_computation(void **state)
{
    (void)state;
    rb_rng rng = {99};
    for (int family = 0; family < RB_FAMILY_COUNT; family++) {
        const rb_family_info *info = rb_family(family);
        for (int t = 0; t < 2; t++) {
            double p[RB_MAX_PARAMS] = {0};
            for (int k = 0; k < info->nparams; k++) {
                const rb_param_info *pi = &info->params[k];
                if (pi->choices) p[k] = 0;
                else if (strcmp(pi->key, "r") == 0) p[k] = rb_rng_uniform(&rng, 1, 6);
                else if (strcmp(pi->key, "sigma") == 0) p[k] = rb_rng_uniform(&rng, 0.3, 1);
                else if (strcmp(pi->key, "n") == 0) p[k] = 3 + 2 * floor(rb_rng_uniform(&rng, 0, 7));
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
            tu_assert_close(m.smoothing, 1 - inband, 1e-9, 1, name);
            tu_assert_close(m.postaliasing, energy - inband, 1e-9, 1, name);
        }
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
    if (!(isfinite(m.smoothing) && m.smoothing >= 0 && m.smoothing < 1 && m.postaliasing >= 0 &&
          m.overshoot >= 0 && isfinite(m.ripple[0])))
        fail_msg("%s: S=%g P=%g O=%g", name, m.smoothing, m.postaliasing, m.overshoot);
}

static void test_every_entry_has_sane_metrics(void **state)
{
    (void)state;
    for (int family = 0; family < RB_FAMILY_COUNT; family++) {
        const rb_family_info *info = rb_family(family);
        double p[RB_MAX_PARAMS] = {0};
        for (int k = 0; k < info->nparams; k++) p[k] = info->params[k].def;
        rb_filter f = rb_filter_make(family, p);
        check_sane(&f);
    }
    const char *sweeps[] = {"named", "table1"};
    for (size_t s = 0; s < RB_COUNT(sweeps); s++) {
        rb_filter *list;
        int n;
        assert_int_equal(rb_metrics_sweep(sweeps[s], &list, &n), RB_OK);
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
        rb_filter f = rb_filter_make(RB_FAMILY_WSINC, p);
        tu_assert_close(sqrt(squared_transform(1, &f)), 0, 1e-10, 1, "h^(1) at a zero radius");
        found += fabs(radii[i] - 4.28) < 0.005;
        found += fabs(radii[i] - 4.78) < 0.005;
    }
    assert_int_equal(found, 2);
}

/* Table 1: every postaliasing value and the smoothing of the cosine bells and of the
 * Gaussians with sigma 0.6 and 0.75 round to the printed digits. The Gaussian sigma = 0.5
 * prints S = 0.81, but its transform is close to exp(-pi^2 f^2 / 2) (truncation at 5 sigma),
 * whose in-band integral (erf(pi/2)/sqrt(pi))^3 gives S = 0.834: see README. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_closed_forms),
        cmocka_unit_test(test_tent_inband_from_closed_form_transform),
        cmocka_unit_test(test_separable_grid_sum_is_cube_of_1d_integral),
        cmocka_unit_test(test_spherical_inband_converges),
        cmocka_unit_test(test_smoothing_postaliasing_match_independent_computation),
        cmocka_unit_test(test_overshoot_closed_forms),
        cmocka_unit_test(test_every_entry_has_sane_metrics),
        cmocka_unit_test(test_wsinc_zero_radii_include_the_papers),
        cmocka_unit_test(test_table1_agrees_with_the_paper),
    };
    return cmocka_run_group_tests(tests, open_device, close_device);
}
