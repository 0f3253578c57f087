/* The median's distribution-free confidence interval (src/study/stats.c): its coverage, checked
 * by drawing, against the binomial coverage computed here independently (Pascal's triangle). */
#include "testutil.h"

#include "common.h"
#include "rng.h"
#include "study/stats.h"

#include <math.h>

/* P(B <= k), B ~ Binomial(n, 1/2), by Pascal's triangle in double (n <= 60). */
static double pascal_cdf(int n, int k)
{
    double row[61] = {1};
    for (int i = 1; i <= n; i++)
        for (int j = i; j > 0; j--) row[j] += row[j - 1];
    double sum = 0;
    for (int j = 0; j <= k; j++) sum += row[j];
    return sum / pow(2, n);
}

static void test_binomial_cdf_matches_pascal(void **state)
{
    (void)state;
    for (int n = 1; n <= 60; n += 7)
        for (int k = 0; k <= n; k += 3)
            tu_assert_close(rb_binomial_half_cdf((size_t)n, (size_t)k), pascal_cdf(n, k), 1e-12, 1,
                            "binomial cdf");
}

/* Few values: no interval reaches 95 %, so [min, max] with its coverage 1 - 2^(1-n); six
 * values reach 96.9 % with [min, max] already. */
static void test_small_samples_give_the_range(void **state)
{
    (void)state;
    double five[] = {5, 1, 4, 2, 3}, six[] = {6, 1, 5, 2, 4, 3};
    rb_interval a = rb_median_interval(five, 5, 0.95), b = rb_median_interval(six, 6, 0.95);
    assert_true(a.median == 3 && a.low == 1 && a.high == 5);
    tu_assert_close(a.level, 1 - pow(2, -4), 1e-15, 1, "coverage of the range of 5");
    assert_true(b.median == 3.5 && b.low == 1 && b.high == 6);
    tu_assert_close(b.level, 1 - pow(2, -5), 1e-15, 1, "coverage of the range of 6");
}

/* 4000 seeded samples of 20 exponential values (true median ln 2): the share of intervals
 * that hold it is the binomial coverage of the chosen order statistics (x_6, x_15: 1 - 2 P(B
 * <= 5) = 0.9586), within 5 standard deviations of a 4000-draw proportion (0.016). */
static void test_interval_covers_the_true_median(void **state)
{
    (void)state;
    const int n = 20, draws = 4000;
    rb_rng rng = {2026};
    int covered = 0;
    double level = 0;
    for (int d = 0; d < draws; d++) {
        double v[20];
        for (int i = 0; i < n; i++) v[i] = -log(1 - rb_rng_uniform(&rng, 0, 1));
        rb_interval r = rb_median_interval(v, n, 0.95);
        covered += r.low <= log(2.0) && log(2.0) <= r.high;
        level = r.level;
    }
    double want = 1 - 2 * pascal_cdf(n, 5);
    tu_assert_close(level, want, 1e-12, 1, "the interval's stated coverage");
    tu_assert_close((double)covered / draws, want, 0.016, 1, "coverage over the draws");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_binomial_cdf_matches_pascal),
        cmocka_unit_test(test_small_samples_give_the_range),
        cmocka_unit_test(test_interval_covers_the_true_median),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
