/* Spec strings (SPEC §3): splitting, refusals, strict numbers, round-trip formatting. */
#include "testutil.h"

#include "common.h"
#include "catalogue/spec.h"
#include "io/number.h"

#include <stdlib.h>
#include <string.h>

static void test_splits_name_and_pairs(void **state)
{
    (void)state;
    rb_spec s;
    assert_int_equal(rb_spec_split("cubic:B=1,C=0", "filter", &s), RB_OK);
    assert_string_equal(s.name, "cubic");
    assert_int_equal(s.count, 2);
    assert_string_equal(rb_spec_take(&s, "C"), "0");
    assert_string_equal(rb_spec_take(&s, "B"), "1");
    assert_null(rb_spec_take(&s, "D"));
    assert_int_equal(rb_spec_check_used(&s, "B, C"), RB_OK);
}

static void test_bare_name_has_no_pairs(void **state)
{
    (void)state;
    rb_spec s;
    assert_int_equal(rb_spec_split("tent", "filter", &s), RB_OK);
    assert_string_equal(s.name, "tent");
    assert_int_equal(s.count, 0);
}

static void test_piece_without_equals_continues_value(void **state)
{
    (void)state;
    rb_spec s;
    assert_int_equal(rb_spec_split("raw:path=a.raw,n=64,64,32,type=u8", "volume", &s), RB_OK);
    assert_int_equal(s.count, 3);
    assert_string_equal(rb_spec_take(&s, "n"), "64,64,32");
}

static void test_refuses_malformed_specs(void **state)
{
    (void)state;
    const char *bad[] = {"", ":B=1", "cubic:", "cubic:B", "cubic:B=", "cubic:=1",
                         "cubic:B=1,B=2", "cubic:B=1,,C=2", "cubic:B=1,"};
    rb_spec s;
    for (size_t i = 0; i < RB_COUNT(bad); i++)
        if (rb_spec_split(bad[i], "filter", &s) != RB_ERR_INPUT) fail_msg("accepted '%s'", bad[i]);
}

static void test_unused_key_is_refused(void **state)
{
    (void)state;
    rb_spec s;
    assert_int_equal(rb_spec_split("cubic:B=1,D=2", "filter", &s), RB_OK);
    rb_spec_take(&s, "B");
    assert_int_equal(rb_spec_check_used(&s, "B, C"), RB_ERR_INPUT);
}

static void test_numbers_are_strict(void **state)
{
    (void)state;
    const char *bad[] = {"", "nan", "inf", "-inf", "1e999", "4x", "0x", " ", "1,5"};
    double v;
    for (size_t i = 0; i < RB_COUNT(bad); i++)
        if (rb_parse_double(bad[i], "r", "spec", &v) != RB_ERR_INPUT) fail_msg("accepted '%s'", bad[i]);
    assert_int_equal(rb_parse_double("-2.5e-1", "r", "spec", &v), RB_OK);
    assert_true(v == -0.25);
    long n;
    assert_int_equal(rb_parse_int("12", "n", "spec", 2, 512, &n), RB_OK);
    assert_int_equal(n, 12);
    assert_int_equal(rb_parse_int("1", "n", "spec", 2, 512, &n), RB_ERR_INPUT);
    assert_int_equal(rb_parse_int("1.5", "n", "spec", 2, 512, &n), RB_ERR_INPUT);
}

/* Shortest round trip: 0.1 prints as 0.1, 1/3 needs 16 digits, and every value reads back. */
static void test_format_is_shortest_round_trip(void **state)
{
    (void)state;
    char buf[40];
    rb_format_double(buf, sizeof buf, 0.1);
    assert_string_equal(buf, "0.1");
    rb_format_double(buf, sizeof buf, 4.78);
    assert_string_equal(buf, "4.78");
    const double values[] = {1.0 / 3, 2.0 / 3, 1e-300, 123456789.123456789, -0.0, 5e-324};
    for (size_t i = 0; i < RB_COUNT(values); i++) {
        rb_format_double(buf, sizeof buf, values[i]);
        assert_true(strtod(buf, NULL) == values[i]);
    }
    rb_format_float(buf, sizeof buf, 0.6f);
    assert_string_equal(buf, "0.6");
    rb_format_float(buf, sizeof buf, 1.0f / 3);
    assert_true(strtof(buf, NULL) == 1.0f / 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_splits_name_and_pairs),
        cmocka_unit_test(test_bare_name_has_no_pairs),
        cmocka_unit_test(test_piece_without_equals_continues_value),
        cmocka_unit_test(test_refuses_malformed_specs),
        cmocka_unit_test(test_unused_key_is_refused),
        cmocka_unit_test(test_numbers_are_strict),
        cmocka_unit_test(test_format_is_shortest_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
