/* Test volumes (SPEC §5, paper §6.1): the ML signal from its formula, lattices, raw files. */
#include "testutil.h"

#include "common.h"
#include "rng.h"
#include "catalogue/volume.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* rho = (1 - sin(pi z/2) + a (1 + cos(2 pi fm cos(pi r/2)))) / (2 (1 + a)), fm = 6, a = 1/4:
 * at the origin cos(12 pi) = 1 gives 1.5/2.5 = 0.6; at z = 1 the z term vanishes: 0.5/2.5;
 * at r = 1 the phase is 0: 0.6; at z = -1: 2.5/2.5 = 1. */
static void test_ml_value_at_known_points(void **state)
{
    (void)state;
    rb_volume v;
    double g[3];
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    tu_assert_close(rb_volume_truth(&v, 0, 0, 0, g), 0.6, 1e-15, 1, "origin");
    tu_assert_close(rb_volume_truth(&v, 0, 0, 1, g), 0.2, 1e-15, 1, "z=1");
    tu_assert_close(rb_volume_truth(&v, 1, 0, 0, g), 0.6, 1e-15, 1, "r=1");
    tu_assert_close(rb_volume_truth(&v, 0, 0, -1, g), 1.0, 1e-15, 1, "z=-1");
    /* r = 0.5: phase 12 pi cos(pi/4) = 6 sqrt(2) pi */
    double want = (1 + 0.25 * (1 + cos(6 * sqrt(2) * TU_PI))) / 2.5;
    tu_assert_close(rb_volume_truth(&v, 0.3, 0.4, 0, g), want, 1e-15, 1, "r=0.5");
    /* the gradient's z part is -(pi/2) cos(pi z/2) / 2.5 */
    tu_assert_close(g[2], -TU_PI / 2 / 2.5, 1e-15, 1, "dz at z=0");
}

static void test_ml_gradient_matches_central_difference(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    rb_rng rng = {5};
    for (int t = 0; t < 5000; t++) {
        double p[3], g[3], h = 1e-6, d[3];
        for (int a = 0; a < 3; a++) p[a] = rb_rng_uniform(&rng, -1, 1);
        rb_volume_truth(&v, p[0], p[1], p[2], g);
        for (int a = 0; a < 3; a++) {
            double q[3] = {p[0], p[1], p[2]}, r[3] = {p[0], p[1], p[2]};
            q[a] += h;
            r[a] -= h;
            d[a] = (rb_volume_truth(&v, q[0], q[1], q[2], g + 0 * a) -
                    rb_volume_truth(&v, r[0], r[1], r[2], g + 0 * a)) / (2 * h);
        }
        rb_volume_truth(&v, p[0], p[1], p[2], g);
        /* |rho'''| <= (2 pi fm pi/2)^3 a/2.5 ~ 1e4 here: difference error h^2 1e4/6 < 1e-8 */
        for (int a = 0; a < 3; a++) tu_assert_close(g[a], d[a], 1e-6, 10, "ML gradient");
    }
}

static void test_lattice_layouts(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml:n=40", &v), RB_OK);
    tu_assert_close(rb_volume_coord(&v, 0, 0), -0.975, 1e-15, 1, "cell x0");
    tu_assert_close(rb_volume_coord(&v, 2, 39), 0.975, 1e-15, 1, "cell x39");
    assert_int_equal(rb_volume_parse("ml:n=41,layout=endpoints", &v), RB_OK);
    tu_assert_close(rb_volume_coord(&v, 1, 0), -1, 1e-15, 1, "endpoint x0");
    tu_assert_close(rb_volume_coord(&v, 1, 40), 1, 1e-15, 1, "endpoint x40");
    tu_assert_close(rb_volume_coord(&v, 1, 20), 0, 1e-15, 1, "endpoint x20");
    /* mkvol's: x_i = -1 + 2i/n */
    assert_int_equal(rb_volume_parse("ml:n=50,layout=corner,lattice=bcc", &v), RB_OK);
    tu_assert_close(rb_volume_coord(&v, 0, 0), -1, 1e-15, 1, "corner x0");
    tu_assert_close(rb_volume_coord(&v, 2, 49), 0.96, 1e-15, 1, "corner x49");
    double x[3];
    rb_volume_point(&v, 50 * 50 * 50, x); /* the second coset's first: (h/2)(1, 1, 1) on */
    tu_assert_close(x[1], -0.98, 1e-15, 1, "corner, second coset");
}

static void test_samples_are_the_signal_at_lattice_points(void **state)
{
    (void)state;
    rb_volume v;
    double g[3];
    assert_int_equal(rb_volume_parse("ml:n=20", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    size_t i = (size_t)((7 * 20 + 3) * 20 + 11);
    double want = rb_volume_truth(&v, rb_volume_coord(&v, 0, 11), rb_volume_coord(&v, 1, 3),
                                  rb_volume_coord(&v, 2, 7), g);
    assert_true(v.samples[i] == (float)want);
    rb_volume_free(&v);
}

/* BCC and FCC volumes (SPEC §17): n^3 samples a coset, the first coset the CC grid of
 * ml:n (cell centres -1 + (i + 1/2) 2/n), coset c shifted by its offset in units of 2/n: BCC's
 * second by (1, 1, 1)/n, FCC's by (1, 1, 0)/n, (1, 0, 1)/n, (0, 1, 1)/n; each sample the
 * signal there. */
static void test_bcc_and_fcc_samples_are_the_signal_at_their_points(void **state)
{
    (void)state;
    const struct {
        const char *spec;
        int cosets, coset;
        double shift[3]; /* of that coset, world units */
    } cases[] = {
        {"ml:n=10,lattice=bcc", 2, 1, {0.1, 0.1, 0.1}},
        {"ml:n=10,lattice=fcc", 4, 1, {0.1, 0.1, 0}},
        {"ml:n=10,lattice=fcc", 4, 2, {0.1, 0, 0.1}},
        {"ml:n=10,lattice=fcc", 4, 3, {0, 0.1, 0.1}},
    };
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        rb_volume v;
        double g[3], x[3];
        assert_int_equal(rb_volume_parse(cases[c].spec, &v), RB_OK);
        assert_int_equal(rb_volume_load(&v), RB_OK);
        assert_int_equal(rb_volume_count(&v), cases[c].cosets * 1000);
        size_t s = (size_t)cases[c].coset * 1000 + (5 * 10 + 4) * 10 + 3; /* (3, 4, 5) */
        const double want[3] = {-0.9 + 0.6 + cases[c].shift[0], -0.9 + 0.8 + cases[c].shift[1],
                                -0.9 + 1.0 + cases[c].shift[2]};
        rb_volume_point(&v, s, x);
        for (int a = 0; a < 3; a++) tu_assert_close(x[a], want[a], 1e-15, 1, cases[c].spec);
        assert_true(v.samples[s] == (float)rb_volume_truth(&v, want[0], want[1], want[2], g));
        rb_volume_point(&v, (5 * 10 + 4) * 10 + 3, x); /* the first coset is ml:n=10's */
        tu_assert_close(x[0], -0.3, 1e-15, 1, "first coset");
        char back[128];
        rb_volume_format(&v, back, sizeof back);
        assert_true(strstr(back, strchr(cases[c].spec, ',') + 1) != NULL);
        rb_volume_free(&v);
    }
}

/* Cell centres -0.975 + 0.05 i inside |x| < 0.5: i = 10..29, 20 per axis. */
static void test_cube_holds_the_centres_inside(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("cube", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    size_t ones = 0;
    for (size_t i = 0; i < rb_volume_count(&v); i++) ones += v.samples[i] == 1.0f;
    assert_int_equal(ones, 20 * 20 * 20);
    rb_volume_free(&v);
}

static void write_file(const char *path, const void *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(data, 1, size, fp), size);
    fclose(fp);
}

/* An empty file at the mkstemp template path (its XXXXXX replaced). */
static void make_temp(char *path)
{
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
}

static void test_raw_reads_little_endian_and_checks_length(void **state)
{
    (void)state;
    char path[] = "/tmp/rb_test_rawXXXXXX";
    make_temp(path);
    unsigned char bytes[4 * 3 * 2 * 2];
    for (int i = 0; i < 24; i++) {
        bytes[2 * i] = (unsigned char)(i & 0xff);
        bytes[2 * i + 1] = 1; /* value i + 256 */
    }
    write_file(path, bytes, sizeof bytes);
    char spec[128];
    rb_volume v;
    snprintf(spec, sizeof spec, "raw:path=%s,n=4,3,2,type=u16", path);
    assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
    assert_int_equal(v.n[0], 4);
    assert_int_equal(v.n[2], 2);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    assert_true(v.samples[0] == 256 && v.samples[23] == 279);
    assert_false(rb_volume_has_truth(&v));
    rb_volume_free(&v);
    snprintf(spec, sizeof spec, "raw:path=%s,n=4,3,3,type=u16", path);
    assert_int_equal(rb_volume_parse(spec, &v), RB_ERR_INPUT);
    snprintf(spec, sizeof spec, "raw:path=%s,n=4,3,2,type=f32", path);
    assert_int_equal(rb_volume_parse(spec, &v), RB_ERR_INPUT);
    snprintf(spec, sizeof spec, "raw:path=%s,n=4,3,type=u16", path);
    assert_int_equal(rb_volume_parse(spec, &v), RB_ERR_INPUT);
    unlink(path);
}

/* A raw f32 volume 4x3x2 with NaN at (3, 0, 1) and at (2, 2, 1): refused at load, naming the
 * first in file order (index 3 + 4 (0 + 3 * 1) = 15) and the count; all +inf the same, with
 * sample (0, 0, 0) and 24 of 24. */
static void test_raw_non_finite_refused_with_first_index(void **state)
{
    (void)state;
    char path[] = "/tmp/rb_test_rawXXXXXX";
    make_temp(path);
    float values[24];
    struct {
        int nan_at[2];
        const char *named;
    } cases[] = {{{15, 22}, "sample (3, 0, 1) is nan (2 of 24 samples"},
                 {{-1, -1}, "sample (0, 0, 0) is inf (24 of 24 samples"}};
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        for (int i = 0; i < 24; i++) values[i] = cases[c].nan_at[0] < 0 ? INFINITY : i * 0.5f;
        for (int k = 0; k < 2; k++)
            if (cases[c].nan_at[k] >= 0) values[cases[c].nan_at[k]] = NAN;
        write_file(path, values, sizeof values); /* little-endian here, as raw is */
        char spec[128];
        snprintf(spec, sizeof spec, "raw:path=%s,n=4,3,2,type=f32", path);
        rb_volume v;
        assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
        assert_int_equal(rb_volume_load(&v), RB_ERR_INPUT);
        if (!strstr(rb_last_error(), cases[c].named) || !strstr(rb_last_error(), "raw '"))
            fail_msg("'%s' does not name '%s'", rb_last_error(), cases[c].named);
        rb_volume_free(&v);
    }
    unlink(path);
}

static void test_spec_round_trip_and_refusals(void **state)
{
    (void)state;
    const char *good[] = {"ml:n=40,fm=6,alpha=0.25", "ml:n=41,fm=6,alpha=0.25,layout=endpoints",
                          "cube:n=40,side=1", "ml:n=24,fm=3.5,alpha=0",
                          "ml:n=32,fm=6,alpha=0.25,layout=corner,lattice=fcc"};
    for (size_t i = 0; i < RB_COUNT(good); i++) {
        rb_volume v;
        char buf[256];
        assert_int_equal(rb_volume_parse(good[i], &v), RB_OK);
        rb_volume_format(&v, buf, sizeof buf);
        assert_string_equal(buf, good[i]);
    }
    const char *bad[] = {"nosuch", "ml:n=1", "ml:n=513", "ml:n=4.5", "ml:fm=0", "ml:alpha=-1", "ml:alpha=nan",
                         "ml:layout=edge", "ml:lattice=hcp", "ml:q=1", "cube:side=3", "cube:side=0",
                         "raw:path=/nonexistent,n=2,2,2,type=u8", "raw:n=2,2,2"};
    for (size_t i = 0; i < RB_COUNT(bad); i++) {
        rb_volume v;
        if (rb_volume_parse(bad[i], &v) != RB_ERR_INPUT) fail_msg("accepted '%s'", bad[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ml_value_at_known_points),
        cmocka_unit_test(test_ml_gradient_matches_central_difference),
        cmocka_unit_test(test_lattice_layouts),
        cmocka_unit_test(test_samples_are_the_signal_at_lattice_points),
        cmocka_unit_test(test_bcc_and_fcc_samples_are_the_signal_at_their_points),
        cmocka_unit_test(test_cube_holds_the_centres_inside),
        cmocka_unit_test(test_raw_reads_little_endian_and_checks_length),
        cmocka_unit_test(test_raw_non_finite_refused_with_first_index),
        cmocka_unit_test(test_spec_round_trip_and_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
