/* The sampling lattices (SPEC §17): CC, BCC and FCC from their definitions, each checked by
 * brute force over its points (densities, nearest neighbours, duals), not from the table. */
#include "testutil.h"

#include "common.h"
#include "catalogue/lattice.h"

#include <math.h>
#include <stdio.h>

static const double origin[3] = {0, 0, 0};

/* Whether x (units of the spacing s) is a point of the lattice `kind` of spacing s: x / s minus
 * some coset's offset is an integer vector. */
static int on_lattice(int kind, double s, const double x[3])
{
    const rb_lattice_kind *l = rb_lattice(kind);
    for (int c = 0; c < l->cosets; c++) {
        int whole = 1;
        for (int a = 0; a < 3; a++) {
            double m = x[a] / s - rb_coset_offset(kind, c, a);
            whole &= fabs(m - round(m)) < 1e-12;
        }
        if (whole) return 1;
    }
    return 0;
}

static double det3(const double m[3][3])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* The definitions of SPEC §17: BCC = Z^3 u (Z^3 + 1/2); FCC = (1/2){m : sum m even}. */
static int defined_member(int kind, const int m[3]) /* m: the point in units of h/2 */
{
    int even = m[0] % 2 == 0 && m[1] % 2 == 0 && m[2] % 2 == 0;
    int odd = (m[0] & 1) && (m[1] & 1) && (m[2] & 1);
    if (kind == RB_LATTICE_CC) return even;
    if (kind == RB_LATTICE_BCC) return even || odd;
    return ((m[0] + m[1] + m[2]) & 1) == 0;
}

/* The cosets hold exactly the points of the definition (every half-integer point within 3 of
 * the origin), and the basis spans the same set: its rows are points, and its determinant is
 * one over the cosets (each coset a CC grid of unit density). */
static void test_cosets_and_basis_are_the_definition(void **state)
{
    (void)state;
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        const rb_lattice_kind *l = rb_lattice(kind);
        for (int i = -6; i <= 6; i++)
            for (int j = -6; j <= 6; j++)
                for (int k = -6; k <= 6; k++) {
                    int m[3] = {i, j, k};
                    double x[3] = {i / 2.0, j / 2.0, k / 2.0};
                    if (on_lattice(kind, 1, x) != defined_member(kind, m))
                        fail_msg("%s: (%g, %g, %g)", l->name, x[0], x[1], x[2]);
                }
        for (int r = 0; r < 3; r++) assert_true(on_lattice(kind, 1, l->basis[r]));
        tu_assert_close(fabs(det3(l->basis)), 1.0 / l->cosets, 1e-15, 1, l->name);
        tu_assert_close(rb_lattice_density(kind, 0.5), l->cosets * 8.0, 1e-12, 1, "density");
    }
}

/* Nearest neighbours by brute force over the points within 2h: CC 6 at h, BCC 8 at h sqrt(3)/2,
 * FCC 12 at h / sqrt(2) (SPEC §17). */
static void test_nearest_neighbours(void **state)
{
    (void)state;
    const double h = 0.7, want_d[] = {1, sqrt(3) / 2, 1 / sqrt(2)};
    const int want_n[] = {6, 8, 12};
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        const rb_lattice_kind *l = rb_lattice(kind);
        double best = INFINITY;
        int count = 0;
        for (int c = 0; c < l->cosets; c++)
            for (int i = -2; i <= 2; i++)
                for (int j = -2; j <= 2; j++)
                    for (int k = -2; k <= 2; k++) {
                        double x[3];
                        rb_lattice_point(kind, h, origin, c, i, j, k, x);
                        double d = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
                        if (d < 1e-12) continue;
                        if (d < best - 1e-12) best = d, count = 0;
                        count += fabs(d - best) <= 1e-12;
                    }
        tu_assert_close(best, h * want_d[kind], 1e-12, 1, l->name);
        assert_int_equal(count, want_n[kind]);
    }
}

/* The dual basis is the reciprocal of the lattice's (b_i . d_j = [i == j]), its points are the
 * dual kind's at the spacing whose density is the lattice's cell volume (CC's at 1/h, FCC's
 * and BCC's at 2/h), and every lattice point dotted with every dual point is an integer. */
static void test_dual_lattices(void **state)
{
    (void)state;
    const double h = 0.35;
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        const rb_lattice_kind *l = rb_lattice(kind), *dl = rb_lattice(l->dual);
        double dual[3][3];
        rb_lattice_dual_basis(kind, h, dual);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double dot = h * (l->basis[i][0] * dual[j][0] + l->basis[i][1] * dual[j][1] +
                                  l->basis[i][2] * dual[j][2]);
                tu_assert_close(dot, i == j, 1e-14, 1, l->name);
            }
        double s = cbrt((double)l->cosets * dl->cosets) / h;
        tu_assert_close(1 / fabs(det3(dual)), dl->cosets / (s * s * s), 1e-12,
                        dl->cosets / (s * s * s), "dual density");
        for (int r = 0; r < 3; r++) assert_true(on_lattice(l->dual, s, dual[r]));
        for (int c = 0; c < l->cosets; c++)
            for (int r = 0; r < 3; r++) {
                double x[3];
                rb_lattice_point(kind, h, origin, c, 1, -2, 3, x);
                double p = x[0] * dual[r][0] + x[1] * dual[r][1] + x[2] * dual[r][2];
                assert_true(fabs(p - round(p)) < 1e-12);
            }
    }
    assert_int_equal(rb_lattice(RB_LATTICE_BCC)->dual, RB_LATTICE_FCC);
    assert_int_equal(rb_lattice(RB_LATTICE_FCC)->dual, RB_LATTICE_BCC);
}

/* At equal sample count N in [-1, 1]^3 (SPEC §17): h_CC = 2 / N^(1/3), h_BCC = 2 (2 / N)^(1/3),
 * h_FCC = 2 (4 / N)^(1/3); and the density times the box's volume is N. */
static void test_spacing_at_equal_sample_count(void **state)
{
    (void)state;
    const double n = 64000, want[] = {2 / cbrt(n), 2 * cbrt(2 / n), 2 * cbrt(4 / n)};
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        double h = rb_lattice_spacing(kind, n, 2);
        tu_assert_close(h, want[kind], 1e-15, 1, rb_lattice(kind)->name);
        tu_assert_close(rb_lattice_density(kind, h) * 8, n, 1e-9, n, "count");
    }
}

static void test_names_parse_and_refuse(void **state)
{
    (void)state;
    for (int kind = 0; kind < RB_LATTICE_KINDS; kind++) {
        int got = -1;
        assert_int_equal(rb_lattice_parse(rb_lattice(kind)->name, "lattice", "ml", &got), RB_OK);
        assert_int_equal(got, kind);
    }
    int got;
    assert_int_equal(rb_lattice_parse("hcp", "lattice", "ml:lattice=hcp", &got), RB_ERR_INPUT);
    assert_string_equal(rb_last_error(),
                        "bad value 'hcp' for lattice in 'ml:lattice=hcp' (allowed: cc, bcc, fcc)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cosets_and_basis_are_the_definition),
        cmocka_unit_test(test_nearest_neighbours),
        cmocka_unit_test(test_dual_lattices),
        cmocka_unit_test(test_spacing_at_equal_sample_count),
        cmocka_unit_test(test_names_parse_and_refuse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
