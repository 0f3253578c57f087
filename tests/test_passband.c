/* Pass-band optimal filters (paper §4.3, SPEC §3.2): the design is minimax for its linear
 * program (no perturbation of the taps lowers the largest error), the identity at offset 0,
 * better with more taps and a narrower band, and the underlying continuous filter is the
 * designed taps and passes constants within the design error. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/passband.h"
#include "rng.h"

#include <stdio.h>

static void test_offset_zero_is_the_identity(void **state)
{
    (void)state;
    const int taps[] = {3, 5, 9, 15};
    for (size_t i = 0; i < RB_COUNT(taps); i++) {
        const rb_passband *d = rb_passband_design(taps[i], 0.3, 64);
        assert_non_null(d);
        for (int k = 0; k < taps[i]; k++)
            tu_assert_close(d->w[k], k == taps[i] / 2, 1e-9, 1, "taps at offset 0");
        tu_assert_close(rb_passband_true_error(taps[i], d->w, 0.3, 0), 0, 1e-9, 1, "error at 0");
    }
}

/* At the LP's optimum every direction in tap space raises the largest linearised error (to
 * first order, or stays level): random directions and each coordinate, at three scales. */
static void test_design_is_minimax(void **state)
{
    (void)state;
    const struct {
        int taps;
        double fm, delta;
    } cases[] = {{5, 0.3, 0.25}, {5, 0.3, 0.5}, {9, 0.4, 0.3}, {7, 0.2, 0.8}, {3, 0.45, 0.6}};
    rb_rng rng = {2024};
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        int n = cases[c].taps;
        double w[15], trial[15], t, fm = cases[c].fm, delta = cases[c].delta;
        assert_int_equal(rb_passband_solve(n, fm, delta, 0, w, &t), RB_OK);
        double best = rb_passband_lp_error(n, w, fm, delta);
        tu_assert_close(best, t, 1e-9, 1, "the LP's objective is the linearised error");
        /* the true modulus on the refined grid is at least the linearised one on the design
         * grid, and at most 1/cos(pi / directions) of it, give or take what |e| gains between
         * design frequencies */
        double truth = rb_passband_true_error(n, w, fm, delta);
        if (!(truth >= best - 1e-12 && truth * cos(TU_PI / RB_PASSBAND_DIRECTIONS) <= 1.05 * best))
            fail_msg("taps %d fm %g offset %g: true error %.9g against linearised %.9g", n, fm,
                     delta, truth, best);
        const double scales[] = {1e-3, 1e-5, 1e-7};
        for (size_t s = 0; s < RB_COUNT(scales); s++) {
            for (int r = 0; r < 2 * n + 40; r++) {
                for (int k = 0; k < n; k++) {
                    double step = r < 2 * n ? (k == r / 2) * (r % 2 ? -1 : 1)
                                            : rb_rng_uniform(&rng, -1, 1);
                    trial[k] = w[k] + scales[s] * step;
                }
                double e = rb_passband_lp_error(n, trial, fm, delta);
                if (e < best - 1e-9)
                    fail_msg("taps %d fm %g offset %g: a perturbation of %g lowers the error "
                             "from %.12g to %.12g", n, fm, delta, scales[s], best, e);
            }
        }
    }
}

/* The design does not depend on how the solver meets the constraints: the paper's two
 * designs and two nearly exact ones (errors 7.5e-5 and 2.9e-5, whose nearly parallel
 * constraints the second stage once dropped, leaving GLPK's taps: offset 0.625 of n = 5,
 * f_m = 0.1 then differed by 4e-4), their rows given to GLPK in the opposite order, give the
 * same taps (the minimax program alone need not: its optimum is often a whole face). */
static void test_design_independent_of_constraint_order(void **state)
{
    (void)state;
    const struct {
        int taps;
        double fm;
    } designs[] = {{5, 0.3}, {9, 0.4}, {5, 0.1}, {7, 0.15}};
    for (size_t c = 0; c < RB_COUNT(designs); c++)
        for (int j = 0; j <= 8; j++) {
            int n = designs[c].taps;
            double a[15], b[15], ta, tb, delta = j / 8.0;
            assert_int_equal(rb_passband_solve(n, designs[c].fm, delta, 0, a, &ta), RB_OK);
            assert_int_equal(rb_passband_solve(n, designs[c].fm, delta, 1, b, &tb), RB_OK);
            tu_assert_close(ta, tb, 1e-10, 1, "the minimax error");
            for (int k = 0; k < n; k++)
                if (fabs(a[k] - b[k]) > 1e-8)
                    fail_msg("passband:n=%d,fm=%g offset %g: tap %d is %.12g or %.12g by the "
                             "constraints' order", n, designs[c].fm, delta, k, a[k], b[k]);
        }
}

static void test_error_falls_with_taps_and_narrower_band(void **state)
{
    (void)state;
    double last = INFINITY;
    for (int n = 3; n <= 11; n += 2) {
        const rb_passband *d = rb_passband_design(n, 0.3, 64);
        assert_non_null(d);
        assert_true(d->true_error < last);
        last = d->true_error;
    }
    last = INFINITY;
    const double fm[] = {0.45, 0.4, 0.3, 0.2, 0.1};
    for (size_t i = 0; i < RB_COUNT(fm); i++) {
        const rb_passband *d = rb_passband_design(5, fm[i], 64);
        assert_non_null(d);
        assert_true(d->true_error < last);
        last = d->true_error;
    }
}

/* h(delta - k) = w_k(delta) / I at the design's offsets (I the integral), and between them
 * sum_k h(u - k) = H_u(0) / I: both within E of 1, so within 2E / (1 - E). */
static void test_continuous_filter_is_the_design(void **state)
{
    (void)state;
    const char *specs[] = {"passband:n=5,fm=0.3", "passband:n=9,fm=0.4,offsets=100"};
    rb_rng rng = {5};
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        int n = (int)f.p[0], m = n / 2, offsets = (int)f.p[2];
        const rb_passband *d = rb_passband_design(n, f.p[1], offsets);
        assert_non_null(d);
        double dw;
        for (int j = 0; j < offsets; j++)
            for (int k = -m; k <= m; k++)
                tu_assert_close(rb_filter_weight(&f, (double)j / offsets - k, &dw) / f.norm,
                                d->w[j * n + k + m], 1e-12, 1, specs[s]);
        double bound = 2 * d->true_error / (1 - d->true_error);
        for (int t = 0; t < 1000; t++) {
            double u = rb_rng_uniform(&rng, 0, 1), sum = 0;
            for (int k = -m - 1; k <= m + 1; k++) sum += rb_filter_weight(&f, u - k, &dw);
            if (fabs(sum - 1) > bound)
                fail_msg("%s: sum_k h(%g - k) = %.12g, more than %g from 1", specs[s], u, sum, bound);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_offset_zero_is_the_identity),
        cmocka_unit_test(test_design_is_minimax),
        cmocka_unit_test(test_design_independent_of_constraint_order),
        cmocka_unit_test(test_error_falls_with_taps_and_narrower_band),
        cmocka_unit_test(test_continuous_filter_is_the_design),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
