/* The field's families (SPEC §15, issue 16) against their definitions: B-splines as repeated
 * box convolutions, partitions of unity; the interpolating families interpolate; windows equal
 * their closed forms; the prefilter poles are roots of the sampled kernels. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "rng.h"

#include <stdio.h>
#include <string.h>

static double weight(const rb_filter *f, double x)
{
    double dw;
    return rb_filter_weight(f, x, &dw);
}

static rb_filter bspline(int n, int prefilter)
{
    char spec[64];
    snprintf(spec, sizeof spec, "bspline:n=%d%s", n, prefilter ? ",prefilter=yes" : "");
    return tu_filter(spec);
}

/* bspline:n=3 is the cubic of B = 1, C = 0 (Mitchell & Netravali), value and slope. */
static void test_bspline3_is_the_bc_cubic(void **state)
{
    (void)state;
    rb_filter b = bspline(3, 0), c = tu_filter("cubic:B=1,C=0");
    rb_rng rng = {11};
    for (int i = 0; i < 1000; i++) {
        double x = rb_rng_uniform(&rng, -2.5, 2.5), db, dc;
        tu_assert_close(rb_filter_weight(&b, x, &db), rb_filter_weight(&c, x, &dc), 1e-14, 1,
                        "bspline:n=3 value");
        tu_assert_close(db, dc, 1e-14, 1, "bspline:n=3 slope");
    }
}

static double shifted_lower(double t, const void *f) { return weight(f, t); }

/* beta^0 is the box on [-1/2, 1/2); beta^n(x) = int_{x-1/2}^{x+1/2} beta^(n-1), by the test's
 * own quadrature; each a partition of unity. */
static void test_bsplines_are_box_convolutions_and_partitions_of_unity(void **state)
{
    (void)state;
    rb_rng rng = {12};
    rb_filter box = bspline(0, 0);
    tu_assert_close(weight(&box, 0.3), 1, 0, 1, "box inside");
    tu_assert_close(weight(&box, 0.7), 0, 0, 1, "box outside");
    for (int n = 0; n <= 7; n++) {
        rb_filter f = bspline(n, 0), lower = bspline(n > 0 ? n - 1 : 0, 0);
        char name[64];
        snprintf(name, sizeof name, "beta^%d", n);
        for (int i = 0; i < 200; i++) {
            double x = rb_rng_uniform(&rng, -4.5, 4.5), sum = 0;
            for (int k = -9; k <= 9; k++) sum += weight(&f, x - k);
            tu_assert_close(sum, 1, 1e-13, 1, name);
            if (n == 0) continue;
            double conv = tu_integrate(shifted_lower, &lower, x - 0.5, x + 0.5, 0.0625);
            tu_assert_close(weight(&f, x), conv, 1e-9, 1, name);
        }
    }
}

/* h(k) = delta_k: the cardinal B-splines, o-MOMS, the Panorama-Tools splines, and (to 1e-6, as
 * issue 16 asks) the windowed sincs normalised by sum. */
static void test_interpolating_families_interpolate(void **state)
{
    (void)state;
    const char *specs[] = {"bspline:n=2,prefilter=yes", "bspline:n=3,prefilter=yes",
                           "bspline:n=4,prefilter=yes", "bspline:n=5,prefilter=yes",
                           "bspline:n=6,prefilter=yes", "bspline:n=7,prefilter=yes",
                           "omoms:n=3", "omoms:n=5", "spline16", "spline36", "spline64",
                           "sinc:r=2,norm=sum", "sinc:r=3,norm=sum", "sinc:r=4,norm=sum",
                           "sinc:r=4,window=kaiser,alpha=6,norm=sum"};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]);
        double tolerance = strstr(specs[i], "norm=sum") ? 1e-6 : 1e-12;
        for (int k = -60; k <= 60; k++)
            tu_assert_close(weight(&f, k), k == 0, tolerance, 1, specs[i]);
    }
}

/* Normalised by sum: sum_m h(x - m) = 1 and sum_m h'(x - m) = 0 at any x, for every window. */
static void test_sum_normalised_sincs_reproduce_constants(void **state)
{
    (void)state;
    const char *windows[] = {"lanczos", "kaiser", "hann", "hamming", "blackman",
                             "blackman-harris", "nuttall", "blackman-nuttall", "welch",
                             "cosine", "box"};
    rb_rng rng = {13};
    for (size_t w = 0; w < RB_COUNT(windows); w++) {
        char spec[80];
        snprintf(spec, sizeof spec, "sinc:r=3.5,window=%s,norm=sum", windows[w]);
        rb_filter f = tu_filter(spec);
        for (int i = 0; i < 100; i++) {
            double x = rb_rng_uniform(&rng, -3, 3), sum = 0, slope = 0;
            for (int m = -8; m <= 8; m++) {
                double dw;
                sum += rb_filter_weight(&f, x - m, &dw);
                slope += dw;
            }
            tu_assert_close(sum, 1, 1e-13, 1, spec);
            tu_assert_close(slope, 0, 1e-12, 1, spec);
        }
    }
}

/* The paper's wsinc:r=4, (1 + cos(pi x / 4)) sinc(x), is the Hann-windowed sinc of half-width 4. */
static void test_hann_sinc_is_the_papers_wsinc(void **state)
{
    (void)state;
    rb_filter a = tu_filter("sinc:r=4,window=hann"), b = tu_filter("wsinc:r=4");
    for (double x = -4.2; x < 4.2; x += 0.0173) {
        double da, db;
        tu_assert_close(rb_filter_weight(&a, x, &da), rb_filter_weight(&b, x, &db), 1e-12, 1,
                        "hann sinc value");
        tu_assert_close(da, db, 1e-11, 1, "hann sinc slope");
    }
}

/* The windows of SPEC §15, written out here. */
static double bessel_i0(double z)
{
    double term = 1, sum = 1;
    for (int k = 1; k < 80; k++) sum += term *= (z / 2) * (z / 2) / ((double)k * k);
    return sum;
}

static double window_closed_form(int w, double u)
{
    double c = TU_PI * u;
    switch (w) {
    case 0: return u == 0 ? 1 : sin(c) / c;
    case 1: return bessel_i0(4 * sqrt(1 - u * u)) / bessel_i0(4);
    case 2: return 0.5 + 0.5 * cos(c);
    case 3: return 0.54 + 0.46 * cos(c);
    case 4: return 0.42 + 0.5 * cos(c) + 0.08 * cos(2 * c);
    case 5: return 0.35875 + 0.48829 * cos(c) + 0.14128 * cos(2 * c) + 0.01168 * cos(3 * c);
    case 6: return 0.355768 + 0.487396 * cos(c) + 0.144232 * cos(2 * c) + 0.012604 * cos(3 * c);
    case 7:
        return 0.3635819 + 0.4891775 * cos(c) + 0.1365995 * cos(2 * c) + 0.0106411 * cos(3 * c);
    case 8: return 1 - u * u;
    case 9: return cos(c / 2);
    default: return 1;
    }
}

static void test_windows_equal_their_closed_forms(void **state)
{
    (void)state;
    const char *windows[] = {"lanczos", "kaiser", "hann", "hamming", "blackman",
                             "blackman-harris", "nuttall", "blackman-nuttall", "welch",
                             "cosine", "box"};
    for (int w = 0; w < (int)RB_COUNT(windows); w++) {
        char spec[80];
        snprintf(spec, sizeof spec, "sinc:r=3,window=%s%s", windows[w], w == 1 ? ",alpha=4" : "");
        rb_filter f = tu_filter(spec);
        double h0 = weight(&f, 0);
        for (double x = -2.95; x < 3; x += 0.05) {
            double sinc = fabs(x) < 1e-12 ? 1 : sin(TU_PI * x) / (TU_PI * x);
            double want = sinc * window_closed_form(w, x / 3) / window_closed_form(w, 0);
            tu_assert_close(weight(&f, x) / h0, want, 1e-12, 1, spec);
        }
    }
}

/* Each pole z of a prefiltered filter is a root of its sampled kernel filter's symbol
 * A(z) = sum_m k(m) z^m, and there are floor(n / 2) of them inside the unit circle. */
static void test_poles_are_roots_of_the_sampled_kernel(void **state)
{
    (void)state;
    const char *specs[] = {"bspline:n=2,prefilter=yes", "bspline:n=3,prefilter=yes",
                           "bspline:n=4,prefilter=yes", "bspline:n=5,prefilter=yes",
                           "bspline:n=6,prefilter=yes", "bspline:n=7,prefilter=yes",
                           "omoms:n=3", "omoms:n=5"};
    const int degree[] = {2, 3, 4, 5, 6, 7, 3, 5};
    for (size_t i = 0; i < RB_COUNT(specs); i++) {
        rb_filter f = tu_filter(specs[i]), kernel;
        double poles[RB_MAX_POLES];
        int npoles = rb_filter_poles(&f, poles);
        assert_int_equal(npoles, degree[i] / 2);
        assert_int_equal(rb_filter_kernel(&f, &kernel), RB_OK);
        for (int p = 0; p < npoles; p++) {
            double z = poles[p], symbol = 0, scale = 0;
            for (int m = -4; m <= 4; m++) {
                symbol += weight(&kernel, m) * pow(z, m);
                scale += fabs(weight(&kernel, m) * pow(z, m));
            }
            assert_true(fabs(z) < 1);
            tu_assert_close(symbol, 0, 1e-13, scale, specs[i]);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bspline3_is_the_bc_cubic),
        cmocka_unit_test(test_bsplines_are_box_convolutions_and_partitions_of_unity),
        cmocka_unit_test(test_interpolating_families_interpolate),
        cmocka_unit_test(test_sum_normalised_sincs_reproduce_constants),
        cmocka_unit_test(test_hann_sinc_is_the_papers_wsinc),
        cmocka_unit_test(test_windows_equal_their_closed_forms),
        cmocka_unit_test(test_poles_are_roots_of_the_sampled_kernel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
