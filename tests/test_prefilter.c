/* The prefilter (SPEC §12, §15): the coefficients it makes from the poles, convolved with the
 * sampled kernel those poles belong to, give back every sample of the zero-padded lattice. */
#include "testutil.h"

#include "common.h"
#include "catalogue/prefilter.h"
#include "rng.h"

#include <stdlib.h>

/* The sampled B-spline of degree n at the integers, beta^n(k) for k = -K..K, times a common
 * denominator (Unser; Thevenaz, Blu & Unser 2000, Table 1): degree 3 (1, 4, 1) / 6,
 * degree 5 (1, 26, 66, 26, 1) / 120, degree 7 (1, 120, 1191, 2416, 1191, 120, 1) / 5040. */
typedef struct {
    int npoles;
    double poles[3]; /* SPEC §15 */
    double taps[4];  /* centre first */
    double denominator;
} sampled_bspline;

static const sampled_bspline bsplines[] = {
    {1, {-0.26794919243112270}, {4, 1}, 6},
    {2, {-0.430575347099973, -0.043096288203264}, {66, 26, 1}, 120},
    {3, {-0.535280430796438, -0.122554615192327, -0.009148694809608}, {2416, 1191, 120, 1}, 5040},
};

/* Index k of an axis of n samples as the edge mode reads it: -1 outside (zero edge), or the
 * nearest edge sample (clamp). */
static int edge_index(int k, int n, int clamp)
{
    if (k >= 0 && k < n) return k;
    return clamp ? (k < 0 ? 0 : n - 1) : -1;
}

/* Along x, y and z of a random lattice: sum_j b_j c[i - j] = s[i], with c = 0 outside (zero
 * edge) or c outside the nearest edge coefficient (clamp), as the kernels read them. */
static void check_inverts(int clamp)
{
    const int n[3] = {9, 6, 4}, count = 9 * 6 * 4;
    float s[9 * 6 * 4], c[9 * 6 * 4];
    rb_rng rng = {5};
    for (int i = 0; i < count; i++) s[i] = c[i] = (float)rb_rng_uniform(&rng, -1, 1);
    for (size_t b = 0; b < RB_COUNT(bsplines); b++) {
        const sampled_bspline *k = &bsplines[b];
        for (int i = 0; i < count; i++) c[i] = s[i];
        assert_int_equal(rb_prefilter(c, n, k->poles, k->npoles, clamp), RB_OK);
        for (int i = 0; i < count; i++) {
            int at[3] = {i % 9, i / 9 % 6, i / 54};
            double sum = 0; /* the separable 3D convolution with the sampled kernel */
            for (int dz = -k->npoles; dz <= k->npoles; dz++)
                for (int dy = -k->npoles; dy <= k->npoles; dy++)
                    for (int dx = -k->npoles; dx <= k->npoles; dx++) {
                        int x = edge_index(at[0] + dx, n[0], clamp);
                        int y = edge_index(at[1] + dy, n[1], clamp);
                        int z = edge_index(at[2] + dz, n[2], clamp);
                        if (x < 0 || y < 0 || z < 0) continue;
                        sum += k->taps[abs(dx)] * k->taps[abs(dy)] * k->taps[abs(dz)] /
                               (k->denominator * k->denominator * k->denominator) *
                               c[(z * n[1] + y) * n[0] + x];
                    }
            /* float coefficients: a few float roundings of values up to ~10 (degree 7) */
            tu_assert_close(sum, s[i], 2e-5, 1, clamp ? "clamp edge" : "zero edge");
        }
    }
}

static void test_prefilter_inverts_the_sampled_bspline_zero_edge(void **state)
{
    (void)state;
    check_inverts(0);
}

static void test_prefilter_inverts_the_sampled_bspline_clamp_edge(void **state)
{
    (void)state;
    check_inverts(1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prefilter_inverts_the_sampled_bspline_zero_edge),
        cmocka_unit_test(test_prefilter_inverts_the_sampled_bspline_clamp_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
