/* The per-brick bounds the renderer skips by (src/jobs/bounds.c): the tap sums against closed
 * forms, and every bound against the reconstruction itself at random points of every brick
 * (the host reference of kernels/reconstruct.h, in double). */
#include "testutil.h"

#include "jobs/bounds.h"
#include "common.h"
#include "kernels/reconstruct.h"
#include "jobs/render.h"
#include "rng.h"
#include "catalogue/volume.h"

#include <stdio.h>
#include <stdlib.h>

/* Tent and B-spline weights are positive and sum to 1 at every offset; Catmull-Rom's
 * (-1/16, 9/16, 9/16, -1/16) at offset 1/2 give the largest sum of |w|, 5/4 per axis. */
static void test_tap_sums_match_closed_forms(void **state)
{
    (void)state;
    const struct {
        const char *spec;
        double abs_max;
    } cases[] = {{"tent", 1}, {"bspline", 1}, {"catmull-rom", 1.25 * 1.25 * 1.25}};
    for (size_t i = 0; i < RB_COUNT(cases); i++) {
        rb_filter f = tu_filter(cases[i].spec);
        rb_tap_sums t;
        rb_filter_tap_sums(&f, &t);
        /* sampled sups: never below the truth, and not far above it */
        assert_true(t.abs_max >= cases[i].abs_max);
        assert_true(t.abs_max <= cases[i].abs_max * 1.02);
        assert_true(t.sum_lo <= 1 && t.sum_hi >= 1);
        assert_true(t.sum_lo >= 0.98 && t.sum_hi <= 1.02);
        assert_true(t.grad_sum_max >= 0 && t.grad_sum_max < 0.05); /* P = 1: grad P = 0 */
    }
}

/* An ml lattice, or the same lattice with samples of uniform noise in [-1, 1] (both signs,
 * no smoothness: the hardest case for a bound built from sample ranges). */
static rb_volume test_volume(int noise)
{
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml:n=14", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    rb_rng rng = {12345};
    for (size_t i = 0; noise && i < rb_volume_count(&v); i++)
        v.samples[i] = (float)rb_rng_uniform(&rng, -1, 1);
    return v;
}

/* f and |grad f| at random points of each brick (faces included) lie within its bounds. */
static void check_bounds(const char *spec, int noise, int edge)
{
    rb_filter f = tu_filter(spec);
    rb_volume v = test_volume(noise);
    rb_bricks b;
    assert_int_equal(rb_bricks_build(&v, &f, edge, RB_BRICK_SIZE, &b), RB_OK);
    rb_rng rng = {777};
    const rb_grid grid = {v.samples, v.n[0], v.n[1], v.n[2], edge};
    int checked = 0;
    for (int z = 0; z < b.count[2]; z++)
        for (int y = 0; y < b.count[1]; y++)
            for (int x = 0; x < b.count[0]; x++) {
                const float *bound = &b.bound[4 * (((size_t)z * b.count[1] + y) * b.count[0] + x)];
                int j[3] = {x, y, z};
                for (int trial = 0; trial < 6; trial++) {
                    double u[3], g[3];
                    for (int a = 0; a < 3; a++) {
                        double lo = j[a] * b.size - 0.5, hi = lo + b.size;
                        lo = fmax(lo, -0.5), hi = fmin(hi, v.n[a] - 0.5); /* the lattice box */
                        u[a] = trial == 0 ? lo : trial == 1 ? hi : rb_rng_uniform(&rng, lo, hi);
                    }
                    double val = rb_reconstruct(&f, &grid, u[0], u[1], u[2], g);
                    double slope = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                    if (val < bound[0] || val > bound[1] || slope > bound[2])
                        fail_msg("%s %s edge %d brick (%d,%d,%d) at (%g,%g,%g): f = %g not in "
                                 "[%g, %g] or |grad f| = %g > %g",
                                 spec, noise ? "noise" : "ml", edge, x, y, z, u[0], u[1], u[2],
                                 val, bound[0], bound[1], slope, bound[2]);
                    checked++;
                }
            }
    assert_true(checked >= 6 * 27);
    rb_bricks_free(&b);
    rb_volume_free(&v);
}

static void test_bounds_hold_on_every_brick(void **state)
{
    (void)state;
    const char *filters[] = {"tent", "bspline", "catmull-rom", "cubic:B=0,C=1", "gauss",
                             "cosbell", "wsinc:r=3.3", "rcosbell", "w3sinc:r=2.5",
                             "passband:n=5,fm=0.3"};
    for (size_t i = 0; i < RB_COUNT(filters); i++)
        for (int noise = 0; noise < 2; noise++)
            for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++)
                check_bounds(filters[i], noise, edge);
}

/* Far above the isosurface of ml (z near 1) the bricks are empty for a positive filter;
 * none is for a volume whose samples straddle the isovalue everywhere. */
static void test_empty_bricks_are_found(void **state)
{
    (void)state;
    rb_filter f = tu_filter("bspline");
    for (int noise = 0; noise < 2; noise++) {
        rb_volume v = test_volume(noise);
        rb_bricks b;
        assert_int_equal(rb_bricks_build(&v, &f, RB_EDGE_CLAMP, RB_BRICK_SIZE, &b), RB_OK);
        int empty = 0, count = b.count[0] * b.count[1] * b.count[2];
        for (int i = 0; i < count; i++) empty += b.bound[4 * i + 1] < 0.5f;
        if (noise) assert_int_equal(empty, 0);
        else assert_true(empty > 0 && empty < count);
        rb_bricks_free(&b);
        rb_volume_free(&v);
    }
}

/* Skipping changes only where each ray's steps land: the same isosurface, fewer
 * reconstructions. Rays grazing a sliver thinner than a step may differ either way, so a
 * few pixels may. */
static void test_skipping_renders_the_same_surface(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    const char *filters[] = {"tent", "bspline", "rcosbell"};
    for (size_t i = 0; i < RB_COUNT(filters); i++) {
        rb_filter f = tu_filter(filters[i]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_render_job job = {&recon, 0.5, rb_camera_default(), 0, NULL};
        job.camera.width = job.camera.height = 96;
        size_t count = 96 * 96, differ = 0;
        rb_pixel *skip = malloc(count * sizeof *skip), *full = malloc(count * sizeof *full);
        assert_non_null(skip), assert_non_null(full);
        assert_int_equal(rb_render(&tu_cl, &job, skip), RB_OK);
        job.full_march = 1;
        assert_int_equal(rb_render(&tu_cl, &job, full), RB_OK);
        double evals_skip = 0, evals_full = 0;
        for (size_t p = 0; p < count; p++) {
            differ += fabs(skip[p].grey - full[p].grey) > 1.0 / 255;
            evals_skip += skip[p].evaluations, evals_full += full[p].evaluations;
        }
        if (differ > count / 200 || evals_skip >= 0.8 * evals_full)
            fail_msg("%s: %zu of %zu pixels differ, %.0f against %.0f reconstructions",
                     filters[i], differ, count, evals_skip, evals_full);
        free(skip), free(full);
        rb_reconstruction_release(&recon);
    }
    rb_volume_free(&v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tap_sums_match_closed_forms),
        cmocka_unit_test(test_bounds_hold_on_every_brick),
        cmocka_unit_test(test_empty_bricks_are_found),
        cmocka_unit_test(test_skipping_renders_the_same_surface),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
