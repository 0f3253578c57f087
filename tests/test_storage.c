/* Storage of the samples (issue 17): each mode against what it promises, by its definition:
 * ZFP reversible is lossless, fixed accuracy keeps the tolerance, fixed rate spends R bits a
 * sample; integers miss by at most half a step; bad specs are refused with the allowed forms. */
#include "testutil.h"

#include "common.h"
#include "catalogue/storage.h"
#include "rng.h"

#include <stdlib.h>
#include <string.h>

#define N 16
#define COUNT (N * N * N)

/* A smooth field with noise on top: ZFP's worst and best cases together. */
static void field(float *s)
{
    rb_rng rng = {17};
    for (int i = 0; i < COUNT; i++) {
        int x = i % N, y = i / N % N, z = i / (N * N);
        s[i] = (float)(sin(0.4 * x) * cos(0.3 * y) + 0.1 * z + 0.01 * rb_rng_uniform(&rng, -1, 1));
    }
}

static rb_storage storage(const char *text)
{
    rb_storage s;
    assert_int_equal(rb_storage_parse(text, &s), RB_OK);
    return s;
}

static void test_reversible_round_trips_bit_exactly(void **state)
{
    (void)state;
    static float s[COUNT], t[COUNT];
    const int n[3] = {N, N, N};
    double bits;
    field(s);
    memcpy(t, s, sizeof s);
    rb_storage st = storage("zfp:reversible");
    assert_int_equal(rb_storage_apply(&st, t, n, 1, &bits), RB_OK);
    assert_memory_equal(s, t, sizeof s);
    assert_true(bits > 0 && bits < 40);
}

static void test_fixed_accuracy_keeps_the_tolerance(void **state)
{
    (void)state;
    static float s[COUNT], t[COUNT];
    const int n[3] = {N, N, N};
    const char *specs[] = {"zfp:accuracy=0.1", "zfp:accuracy=0.001", "zfp:accuracy=1e-05"};
    const double tolerance[] = {0.1, 0.001, 1e-5};
    double last = 0;
    field(s);
    for (int k = 0; k < 3; k++) {
        double bits, worst = 0;
        memcpy(t, s, sizeof s);
        rb_storage st = storage(specs[k]);
        assert_int_equal(rb_storage_apply(&st, t, n, 1, &bits), RB_OK);
        for (int i = 0; i < COUNT; i++) worst = fmax(worst, fabs((double)t[i] - s[i]));
        assert_true(worst <= tolerance[k]);
        assert_true(bits > last); /* tighter costs more */
        last = bits;
    }
}

/* No header is written: the stream is R bits for each of the n^3 samples (n a multiple of 4,
 * whole blocks), R n^3 / 8 bytes. */
static void test_fixed_rate_spends_r_bits_a_sample(void **state)
{
    (void)state;
    static float s[COUNT];
    const int n[3] = {N, N, N};
    const double rates[] = {1, 2, 4, 8, 16};
    for (int k = 0; k < 5; k++) {
        double bits;
        field(s);
        rb_storage st = {RB_STORE_ZFP_RATE, rates[k]};
        assert_int_equal(rb_storage_apply(&st, s, n, 1, &bits), RB_OK);
        tu_assert_close(bits * COUNT / 8, rates[k] * COUNT / 8, 0, 1, "fixed-rate bytes");
    }
}

/* u8 and u16: every sample within half a step (range / (2^b - 1) / 2) of its value, plus the
 * float rounding of the decoded value; the extremes exact. */
static void test_integers_miss_by_half_a_step(void **state)
{
    (void)state;
    static float s[COUNT], t[COUNT];
    const int n[3] = {N, N, N};
    const char *specs[] = {"u8", "u16"};
    const int widths[] = {8, 16};
    field(s);
    float lo = s[0], hi = s[0];
    for (int i = 0; i < COUNT; i++) lo = fminf(lo, s[i]), hi = fmaxf(hi, s[i]);
    for (int k = 0; k < 2; k++) {
        double bits, half = ((double)hi - lo) / (ldexp(1, widths[k]) - 1) / 2;
        memcpy(t, s, sizeof s);
        rb_storage st = storage(specs[k]);
        assert_int_equal(rb_storage_apply(&st, t, n, 1, &bits), RB_OK);
        assert_true(bits == widths[k]);
        for (int i = 0; i < COUNT; i++)
            assert_true(fabs((double)t[i] - s[i]) <= half + 4e-7 * fabs(s[i]) + 1e-12);
    }
}

static void test_specs_round_trip_and_bad_ones_are_refused(void **state)
{
    (void)state;
    const char *good[] = {"f32", "u16", "u8", "zfp:rate=4", "zfp:rate=0.5", "zfp:accuracy=0.001",
                          "zfp:precision=12", "zfp:reversible"};
    for (size_t i = 0; i < RB_COUNT(good); i++) {
        char text[64];
        rb_storage s = storage(good[i]);
        rb_storage_format(&s, text, sizeof text);
        assert_string_equal(text, good[i]);
    }
    const char *bad[] = {"zfp:rate=0", "zfp:rate=33", "zfp:accuracy=-1", "zfp:accuracy=0",
                         "zfp:precision=1.5", "zfp:precision=0", "zfp:tolerance=1", "zfp:",
                         "zfp:rate=4,accuracy=1", "u12", "", "zfp:rate=x"};
    for (size_t i = 0; i < RB_COUNT(bad); i++) {
        rb_storage s;
        if (rb_storage_parse(bad[i], &s) != RB_ERR_INPUT) fail_msg("accepted '%s'", bad[i]);
    }
}

/* A lattice's cosets (grids one after another): ZFP takes each grid as its own field, so two
 * grids stored together are each grid stored alone, and their bits the mean; u8 takes one
 * range over both, so every sample lies on one grid of 255 steps from the lowest. */
static void test_grids_are_stored_as_their_cosets(void **state)
{
    (void)state;
    static float s[2 * COUNT], t[2 * COUNT], one[COUNT];
    const int n[3] = {N, N, N};
    field(s);
    for (int i = 0; i < COUNT; i++) s[COUNT + i] = 3 + 2 * s[i];
    double both, first, second;
    rb_storage st = storage("zfp:rate=8");
    memcpy(t, s, sizeof s);
    assert_int_equal(rb_storage_apply(&st, t, n, 2, &both), RB_OK);
    for (int g = 0; g < 2; g++) {
        memcpy(one, s + g * COUNT, sizeof one);
        assert_int_equal(rb_storage_apply(&st, one, n, 1, g ? &second : &first), RB_OK);
        assert_memory_equal(one, t + g * COUNT, sizeof one);
    }
    tu_assert_close(both, (first + second) / 2, 1e-12, 1, "bits");
    st = storage("u8");
    memcpy(t, s, sizeof s);
    assert_int_equal(rb_storage_apply(&st, t, n, 2, &both), RB_OK);
    float lo = t[0], hi = t[0];
    for (int i = 0; i < 2 * COUNT; i++) lo = fminf(lo, t[i]), hi = fmaxf(hi, t[i]);
    for (int i = 0; i < 2 * COUNT; i++) {
        double q = (t[i] - (double)lo) / ((hi - (double)lo) / 255);
        tu_assert_close(q, round(q), 1e-3, 1, "u8 step");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reversible_round_trips_bit_exactly),
        cmocka_unit_test(test_fixed_accuracy_keeps_the_tolerance),
        cmocka_unit_test(test_fixed_rate_spends_r_bits_a_sample),
        cmocka_unit_test(test_integers_miss_by_half_a_step),
        cmocka_unit_test(test_specs_round_trip_and_bad_ones_are_refused),
        cmocka_unit_test(test_grids_are_stored_as_their_cosets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
