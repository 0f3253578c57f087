/* Box splines by de Boor's recurrence (catalogue/boxspline.h) against what box splines are by
 * definition and the facts SPEC §17 states: the convolution M_{Xi u xi}(x) = integral of M_Xi
 * along xi, by quadrature here; partition of unity over the lattice the directions generate;
 * the linear BCC box spline interpolates; linear functions reproduced; the gradient the
 * derivative of the value. */
#include "testutil.h"

#include "common.h"
#include "rng.h"
#include "catalogue/boxspline.h"
#include "catalogue/lattice.h"
#include "kernels/boxsplines.h"

#include <math.h>
#include <stdio.h>

#define H 0.5 /* the lattices' cubic spacing */

/* BCC's four nearest-neighbour directions (h/2)(±1, ±1, 1) with an even count of minus signs
 * turned so, as (h/2)(1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1); `twice`: each twice (the
 * quintic). */
static rb_box bcc_box(int twice)
{
    static const double d[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    rb_box b = {0, {{0}}};
    for (int r = 0; r <= twice; r++)
        for (int i = 0; i < 4; i++, b.n++)
            for (int a = 0; a < 3; a++) b.xi[b.n][a] = H / 2 * d[i][a];
    return b;
}

/* FCC's six directions (h/2)(1, ±1, 0) and their permutations. */
static rb_box fcc_box(void)
{
    static const double d[6][3] = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
    rb_box b = {6, {{0}}};
    for (int i = 0; i < 6; i++)
        for (int a = 0; a < 3; a++) b.xi[i][a] = H / 2 * d[i][a];
    return b;
}

/* sum over the lattice points p within reach of x of M(x - p) / density (and of
 * M(x - p) p / density into first). */
static double lattice_sum(const rb_box *b, int kind, const double x[3], double first[3])
{
    const rb_lattice_kind *l = rb_lattice(kind);
    const double origin[3] = {0, 0, 0};
    double sum = 0;
    if (first) first[0] = first[1] = first[2] = 0;
    for (int c = 0; c < l->cosets; c++)
        for (int i = -5; i <= 5; i++)
            for (int j = -5; j <= 5; j++)
                for (int k = -5; k <= 5; k++) {
                    double p[3], d[3];
                    rb_lattice_point(kind, H, origin, c, i, j, k, p);
                    for (int a = 0; a < 3; a++) d[a] = x[a] - p[a];
                    double w = rb_box_value(b, d, NULL) / rb_lattice_density(kind, H);
                    sum += w;
                    for (int a = 0; first && a < 3; a++) first[a] += w * p[a];
                }
    return sum;
}

static void random_point(rb_rng *rng, double x[3])
{
    for (int a = 0; a < 3; a++) x[a] = rb_rng_uniform(rng, -H, H);
}

/* Partition of unity on the lattice the directions generate, and linear functions reproduced
 * (sum M(x - p) p = x: approximation order at least 2), at random points. */
static void test_partition_of_unity_and_linear_reproduction(void **state)
{
    (void)state;
    const struct {
        rb_box b;
        int kind, points;
        const char *name;
    } cases[] = {{bcc_box(0), RB_LATTICE_BCC, 40, "bcc linear"},
                 {fcc_box(), RB_LATTICE_FCC, 20, "fcc six-direction"},
                 {bcc_box(1), RB_LATTICE_BCC, 2, "bcc quintic"}};
    rb_rng rng = {7};
    for (size_t c = 0; c < RB_COUNT(cases); c++)
        for (int i = 0; i < cases[c].points; i++) {
            double x[3], first[3];
            random_point(&rng, x);
            tu_assert_close(lattice_sum(&cases[c].b, cases[c].kind, x, first), 1, 1e-12, 1,
                            cases[c].name);
            for (int a = 0; a < 3; a++) tu_assert_close(first[a], x[a], 1e-12, 1, cases[c].name);
        }
}

/* The linear BCC box spline interpolates: 1 at its centre over the density, 0 at every other
 * BCC point. */
static void test_linear_bcc_interpolates(void **state)
{
    (void)state;
    rb_box b = bcc_box(0);
    const double origin[3] = {0, 0, 0};
    for (int c = 0; c < 2; c++)
        for (int i = -2; i <= 2; i++)
            for (int j = -2; j <= 2; j++)
                for (int k = -2; k <= 2; k++) {
                    double p[3];
                    rb_lattice_point(RB_LATTICE_BCC, H, origin, c, i, j, k, p);
                    double v = rb_box_value(&b, p, NULL) / rb_lattice_density(RB_LATTICE_BCC, H);
                    tu_assert_close(v, c == 0 && !i && !j && !k, 1e-12, 1, "bcc linear");
                }
}

typedef struct {
    const rb_box *lower;
    const double *x, *xi;
} along;

static double lower_at(double s, const void *ctx)
{
    const along *g = ctx;
    double y[3] = {g->x[0] - s * g->xi[0], g->x[1] - s * g->xi[1], g->x[2] - s * g->xi[2]};
    return rb_box_value(g->lower, y, NULL);
}

/* M_{Xi u xi}(x) = integral over s in [-1/2, 1/2] of M_Xi(x - s xi) (centred forms): each box
 * spline from the one with a column fewer, by adaptive Simpson quadrature on 64 pieces (the
 * integrand is piecewise polynomial). */
static void test_one_column_more_is_a_convolution(void **state)
{
    (void)state;
    rb_box lin = bcc_box(0), fcc = fcc_box();
    rb_box fcc5 = fcc;
    fcc5.n = 5;
    rb_box lin3 = lin;
    lin3.n = 3;
    const struct {
        const rb_box *upper, *lower;
        int column;
    } cases[] = {{&lin, &lin3, 3}, {&fcc, &fcc5, 5}};
    rb_rng rng = {11};
    for (size_t c = 0; c < RB_COUNT(cases); c++)
        for (int i = 0; i < 10; i++) {
            double x[3];
            random_point(&rng, x);
            along g = {cases[c].lower, x, cases[c].upper->xi[cases[c].column]};
            double want = tu_integrate(lower_at, &g, -0.5, 0.5, 1.0 / 64);
            tu_assert_close(rb_box_value(cases[c].upper, x, NULL), want, 1e-9,
                            fmax(1, fabs(want)), "convolution");
        }
}

/* The gradient is the value's derivative: central differences of step 1e-6 at random points
 * (a knot plane within the step is unlikely, and would show as a miss). */
static void test_gradient_is_the_derivative(void **state)
{
    (void)state;
    rb_box boxes[] = {bcc_box(0), fcc_box()};
    rb_rng rng = {5};
    for (size_t c = 0; c < RB_COUNT(boxes); c++)
        for (int i = 0; i < 20; i++) {
            double x[3], g[3], e = 1e-6;
            random_point(&rng, x);
            rb_box_value(&boxes[c], x, g);
            for (int a = 0; a < 3; a++) {
                double hi[3] = {x[0], x[1], x[2]}, lo[3] = {x[0], x[1], x[2]};
                hi[a] += e, lo[a] -= e;
                double d = (rb_box_value(&boxes[c], hi, NULL) - rb_box_value(&boxes[c], lo, NULL)) / (2 * e);
                tu_assert_close(g[a], d, 1e-5, fmax(1, fabs(d)), "gradient");
            }
        }
}

/* The kernels' closed form of the linear BCC box spline (kernels/boxsplines.h) is the
 * recurrence's over the density, value and gradient, at random points of its support and
 * beyond (units of h). */
static void test_closed_form_bcc_linear(void **state)
{
    (void)state;
    rb_box b = bcc_box(0);
    const double density = rb_lattice_density(RB_LATTICE_BCC, H);
    rb_rng rng = {13};
    for (int i = 0; i < 2000; i++) {
        double x[3], g[3], want_g[3], u[3];
        for (int a = 0; a < 3; a++) u[a] = rb_rng_uniform(&rng, -1.2, 1.2), x[a] = u[a] * H;
        double want = rb_box_value(&b, x, want_g) / density;
        tu_assert_close(rb_box_bcc_linear(u[0], u[1], u[2], g), want, 1e-14, 1, "value");
        for (int a = 0; a < 3; a++) /* d/du = H d/dx */
            tu_assert_close(g[a], want_g[a] * H / density, 1e-12, 1, "gradient");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_partition_of_unity_and_linear_reproduction),
        cmocka_unit_test(test_linear_bcc_interpolates),
        cmocka_unit_test(test_one_column_more_is_a_convolution),
        cmocka_unit_test(test_gradient_is_the_derivative),
        cmocka_unit_test(test_closed_form_bcc_linear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
