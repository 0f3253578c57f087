/* Quality measures (SPEC §7): exact against itself, the tent's value error against an
 * independent trilinear interpolation written here, the true-isosurface points. */
#include "testutil.h"

#include "common.h"
#include "jobs/quality.h"
#include "rng.h"
#include "catalogue/volume.h"

#include <stdlib.h>

static rb_cl cl;
static rb_volume v;
static rb_quality_ctx ctx;

static int setup(void **state)
{
    (void)state;
    tu_open_device(&cl);
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    rb_quality_options opt = rb_quality_defaults();
    opt.value_points = 20000;
    opt.surface_points = 2000;
    opt.camera.width = opt.camera.height = 64;
    assert_int_equal(rb_quality_init(&ctx, &cl, &v, &opt), RB_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rb_quality_release(&ctx);
    rb_volume_free(&v);
    rb_cl_close(&cl);
    return 0;
}

/* The exact signal through the same pipeline: identical render, so no image error; value
 * and gradient differ from the double-precision truth only by float rounding. */
static void test_exact_against_itself_is_zero(void **state)
{
    (void)state;
    rb_quality q;
    rb_reconstruction exact = tu_reconstruction(ctx.volume, NULL, RB_EDGE_ZERO);
    assert_int_equal(rb_quality_measure(&ctx, &exact, &q), RB_OK);
    assert_true(q.image_rms == 0);
    assert_true(q.mask_mismatch == 0);
    assert_true(q.rms_error < 1e-6 && q.max_error < 1e-5);
    assert_true(q.angle_mean_deg < 0.01);
}

static float sample(int i, int j, int k)
{
    if (i < 0 || j < 0 || k < 0 || i >= v.n[0] || j >= v.n[1] || k >= v.n[2]) return 0;
    return v.samples[((size_t)k * v.n[1] + j) * v.n[0] + i];
}

/* Trilinear interpolation from its textbook form: the 8 corners weighted by the fractions. */
static double trilinear(const double *p)
{
    double u[3], w[3];
    int c[3];
    for (int a = 0; a < 3; a++) {
        u[a] = (p[a] - v.origin[a]) / v.spacing[a];
        c[a] = (int)floor(u[a]);
        w[a] = u[a] - c[a];
    }
    double sum = 0;
    for (int corner = 0; corner < 8; corner++) {
        int dx = corner & 1, dy = corner >> 1 & 1, dz = corner >> 2;
        double weight = (dx ? w[0] : 1 - w[0]) * (dy ? w[1] : 1 - w[1]) * (dz ? w[2] : 1 - w[2]);
        sum += weight * sample(c[0] + dx, c[1] + dy, c[2] + dz);
    }
    return sum;
}

static void test_tent_value_error_matches_independent_computation(void **state)
{
    (void)state;
    rb_filter tent = tu_filter("tent");
    rb_quality q;
    rb_reconstruction r = tu_reconstruction(ctx.volume, &tent, RB_EDGE_ZERO);
    assert_int_equal(rb_quality_measure(&ctx, &r, &q), RB_OK);
    double sum = 0, max = 0;
    for (size_t i = 0; i < ctx.opt.value_points; i++) {
        double e = fabs(trilinear(ctx.points + 3 * i) - ctx.truth[i]);
        sum += e * e;
        max = fmax(max, e);
    }
    /* the device interpolates in float: 1e-6 of the unit signal range */
    tu_assert_close(q.rms_error, sqrt(sum / ctx.opt.value_points), 1e-6, 1, "tent rms");
    tu_assert_close(q.max_error, max, 1e-6, 1, "tent max");
    assert_true(q.angle_p95_deg >= q.angle_mean_deg * 0.5 && q.angle_p95_deg <= 180);
}

/* The points for the gradient error lie on the true isosurface, in the box. */
static void test_surface_points_on_true_isosurface(void **state)
{
    (void)state;
    assert_true(ctx.nsurface > ctx.opt.surface_points * 9 / 10);
    for (size_t i = 0; i < ctx.nsurface; i++) {
        const double *p = ctx.surface + 3 * i;
        double g[3];
        tu_assert_close(rb_volume_truth(&v, p[0], p[1], p[2], g), 0.5, 1e-12, 1, "surface");
        assert_true(fabs(p[0]) <= 0.7 && fabs(p[1]) <= 0.7 && fabs(p[2]) <= 0.7);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_against_itself_is_zero),
        cmocka_unit_test(test_tent_value_error_matches_independent_computation),
        cmocka_unit_test(test_surface_points_on_true_isosurface),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
