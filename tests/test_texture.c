/* The texture unit (issue 17), emulated and real: tent:weights=8bit rounds the trilinear
 * fetch's fraction to 1/256; bspline:weights=8bit forms the cubic B-spline from Sigg &
 * Hadwiger's linear fetches, each fraction rounded so; weights=texture has the device's texture
 * unit do those fetches. Expected values from the rounding
 * itself: a fraction off by at most 1/512 moves a fetch by at most 1/512 of the difference of
 * its two samples. Host (double) and device (float) both. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "jobs/probe.h"
#include "rng.h"
#include "catalogue/volume.h"

#include <stdlib.h>

#define HALF_STEP (1.0 / 512)
#define N 16

/* ml:n=16 (cell layout: u = (p - origin) / spacing), with its samples replaced by the ramp
 * f(i, j, k) = i when ramp is set. */
static rb_volume volume(int ramp)
{
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml:n=16", &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    for (size_t i = 0; ramp && i < rb_volume_count(&v); i++) v.samples[i] = (float)(i % N);
    return v;
}

/* count points whose lattice positions lie in [3, N - 4] on every axis (no tap reaches the
 * edge); their lattice positions into u. */
static double *interior_points(const rb_volume *v, int count, unsigned long long seed, double *u)
{
    double *xyz = malloc(3 * count * sizeof(double));
    assert_non_null(xyz);
    rb_rng rng = {seed};
    for (int i = 0; i < 3 * count; i++) {
        u[i] = rb_rng_uniform(&rng, 3, N - 4);
        xyz[i] = v->origin[i % 3] + u[i] * v->spacing[i % 3];
    }
    return xyz;
}

/* Value and world gradient at the points, on the host and on the device. */
static void probe_both(const rb_volume *v, const char *spec, const double *xyz, int count,
                       double *host, float *dev)
{
    rb_filter f = tu_filter(spec);
    rb_reconstruction recon = tu_reconstruction(v, &f, RB_EDGE_ZERO);
    rb_probe_job job = {.recon = &recon};
    rb_probe_host(&job, xyz, count, host);
    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
    rb_reconstruction_release(&recon);
}

/* On the ramp both exact filters give u_x (they reproduce linear functions); the 8-bit ones
 * within 1/512 of it, and over 4000 points the worst comes near that bound (the rounding is
 * there and is no coarser). Along y and z, where the ramp is constant, each pair's total weight
 * is kept, so the gradient there stays 0; along x the tent's derivative is the exact difference
 * (1 a sample), the B-spline's derivative pairs sum to at most 3/4 each (|w0' + w1'| =
 * |2a^2 - 2a - 1| / 2), so it is within 1.5/512 of 1. */
static void test_ramp_within_half_a_step(void **state)
{
    (void)state;
    const int count = 4000;
    static const struct {
        const char *spec;
        double value_bound, slope_bound, worst_at_least;
    } cases[] = {{"tent:weights=8bit", HALF_STEP, 0, 0.95 * HALF_STEP},
                 {"bspline:weights=8bit", HALF_STEP, 1.5 * HALF_STEP, 0.5 * HALF_STEP}};
    rb_volume v = volume(1);
    double *u = malloc(3 * count * sizeof(double)), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    double *xyz = interior_points(&v, count, 7, u);
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        probe_both(&v, cases[c].spec, xyz, count, host, dev);
        double worst = 0, h = v.spacing[0];
        for (int i = 0; i < count; i++) {
            double e = fabs(host[4 * i] - u[3 * i]);
            worst = fmax(worst, e);
            tu_assert_close(host[4 * i], u[3 * i], cases[c].value_bound + 1e-12, 1, cases[c].spec);
            tu_assert_close(dev[4 * i], u[3 * i], cases[c].value_bound + 2e-5, 1, cases[c].spec);
            tu_assert_close(host[4 * i + 1] * h, 1, cases[c].slope_bound + 1e-12, 1, cases[c].spec);
            tu_assert_close(dev[4 * i + 1] * h, 1, cases[c].slope_bound + 1e-5, 1, cases[c].spec);
            for (int a = 2; a < 4; a++) {
                tu_assert_close(host[4 * i + a] * h, 0, 1e-12, 1, cases[c].spec);
                tu_assert_close(dev[4 * i + a] * h, 0, 1e-5, 1, cases[c].spec);
            }
        }
        if (worst < cases[c].worst_at_least)
            fail_msg("%s: worst error %g on the ramp, the rounding should reach %g", cases[c].spec,
                     worst, cases[c].worst_at_least);
        print_message("%s: worst value error on the ramp %.3f/512\n", cases[c].spec, worst * 512);
    }
    free(u);
    free(host);
    free(dev);
    free(xyz);
    rb_volume_free(&v);
}

/* On the ml samples: trilinear interpolation is linear in each fraction, so moving the three
 * fractions by at most 1/512 moves the value by at most 3/512 of the range R of the cell's
 * eight samples. */
static void test_tent_within_the_cell_bound(void **state)
{
    (void)state;
    const int count = 4000;
    rb_volume v = volume(0);
    double *u = malloc(3 * count * sizeof(double)), *exact = malloc(4 * count * sizeof(double));
    double *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float)), *dev_exact = malloc(4 * count * sizeof(float));
    double *xyz = interior_points(&v, count, 9, u);
    probe_both(&v, "tent", xyz, count, exact, dev_exact);
    probe_both(&v, "tent:weights=8bit", xyz, count, host, dev);
    int moved = 0;
    for (int i = 0; i < count; i++) {
        int c[3];
        for (int a = 0; a < 3; a++) c[a] = (int)floor(u[3 * i + a]);
        float lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < 8; k++) {
            float s = v.samples[((size_t)(c[2] + (k >> 2)) * N + c[1] + (k >> 1 & 1)) * N + c[0] + (k & 1)];
            lo = fminf(lo, s);
            hi = fmaxf(hi, s);
        }
        double bound = 3 * HALF_STEP * (hi - lo);
        tu_assert_close(host[4 * i], exact[4 * i], bound + 1e-12, 1, "tent:weights=8bit");
        tu_assert_close(dev[4 * i], dev_exact[4 * i], bound + 2e-6, 1, "tent:weights=8bit (device)");
        moved += host[4 * i] != exact[4 * i];
    }
    if (moved < count / 2) fail_msg("only %d of %d values changed by the rounding", moved, count);
    free(u);
    free(exact);
    free(host);
    free(dev);
    free(dev_exact);
    free(xyz);
    rb_volume_free(&v);
}

/* Where every fraction is a whole number of 1/256 there is nothing to round: the 8-bit tent is
 * the tent there, exactly. */
static void test_tent_exact_on_the_fixed_point_grid(void **state)
{
    (void)state;
    enum { count = 500 };
    rb_volume v = volume(0);
    double xyz[3 * count], exact[4 * count], host[4 * count];
    float dev[4 * count], dev_exact[4 * count];
    rb_rng rng = {11};
    for (int i = 0; i < 3 * count; i++) {
        double u = 3 + floor(rb_rng_uniform(&rng, 0, 9 * 256)) / 256;
        xyz[i] = v.origin[i % 3] + u * v.spacing[i % 3];
    }
    probe_both(&v, "tent", xyz, count, exact, dev_exact);
    probe_both(&v, "tent:weights=8bit", xyz, count, host, dev);
    for (int i = 0; i < count; i++) {
        tu_assert_close(host[4 * i], exact[4 * i], 1e-13, 1, "grid");
        tu_assert_close(dev[4 * i], dev_exact[4 * i], 1e-6, 1, "grid (device)");
    }
    rb_volume_free(&v);
}

/* weights=texture: the device's own texture unit (an image3d_t with linear filtering) forms the
 * fetches; the host reference takes the exact weights. A CPU device (PoCL) filters in float, so
 * there the texture filters are their software filters within float rounding: value and
 * gradient within 1e-5 of the host (scale: 1 and the largest gradient), at points inside and
 * outside the lattice, in both edge modes. A GPU's texture unit holds its fractions in 8 bits:
 * there each of the three axes' fetches may move by 1/512 of the samples' range (at most 1). */
static void test_texture_is_the_filter_within_float_rounding(void **state)
{
    (void)state;
    enum { count = 3000 };
    static const char *const specs[] = {"tent-texture", "bspline-texture",
                                        "cubic-prefiltered-texture"};
    rb_volume v = volume(0);
    double *xyz = malloc(3 * count * sizeof(double)), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    rb_rng rng = {13};
    for (int i = 0; i < 3 * count; i++) xyz[i] = rb_rng_uniform(&rng, -1.3, 1.3);
    cl_device_type type;
    assert_int_equal(clGetDeviceInfo(tu_cl.device, CL_DEVICE_TYPE, sizeof type, &type, NULL),
                     CL_SUCCESS);
    double tol = type & CL_DEVICE_TYPE_CPU ? 1e-5 : 3 * HALF_STEP;
    for (size_t k = 0; k < RB_COUNT(specs); k++)
        for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++) {
            rb_filter f = tu_filter(specs[k]);
            assert_true(rb_filter_texture(&f));
            rb_reconstruction recon = tu_reconstruction(&v, &f, edge);
            rb_probe_job job = {.recon = &recon};
            rb_probe_host(&job, xyz, count, host);
            assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
            double gscale = 1;
            for (int i = 0; i < 4 * count; i++) gscale = fmax(gscale, i % 4 ? fabs(host[i]) : 0);
            for (int i = 0; i < 4 * count; i++)
                tu_assert_close(dev[i], host[i], tol, i % 4 ? gscale : 1, specs[k]);
            rb_reconstruction_release(&recon);
        }
    free(xyz);
    free(host);
    free(dev);
    rb_volume_free(&v);
}

/* The texture's gradient is the fetches of the derivative's weights: the other modes are
 * refused, as are the bound kernels (no loads to split from the arithmetic). */
static void test_texture_refuses_what_it_cannot_do(void **state)
{
    (void)state;
    rb_volume v = volume(0);
    rb_filter f = tu_filter("tent-texture");
    rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
    assert_int_equal(rb_reconstruction_set_gradient(&recon, RB_GRADIENT_CENTRAL), RB_ERR_INPUT);
    assert_int_equal(rb_reconstruction_set_gradient(&recon, RB_GRADIENT_LATTICE), RB_ERR_INPUT);
    double xyz[3] = {0, 0, 0};
    float out[4];
    rb_probe_job job = {.recon = &recon, .value_only = 1, .bound = RB_BOUND_LOADS};
    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, 1, out), RB_ERR_INPUT);
    rb_reconstruction_release(&recon);
    rb_volume_free(&v);
}

/* The 8-fetch scheme is the cubic's: other degrees refuse weights=8bit. */
static void test_8bit_weights_need_the_cubic(void **state)
{
    (void)state;
    rb_filter f;
    assert_int_equal(rb_filter_parse("bspline:n=5,weights=8bit", &f), RB_ERR_INPUT);
    assert_int_equal(rb_filter_parse("bspline:n=3,prefilter=yes,weights=8bit", &f), RB_OK);
    assert_int_equal(rb_filter_parse("tent:weights=4bit", &f), RB_ERR_INPUT);
    assert_int_equal(rb_filter_parse("bspline:n=2,weights=texture", &f), RB_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ramp_within_half_a_step),
        cmocka_unit_test(test_tent_within_the_cell_bound),
        cmocka_unit_test(test_tent_exact_on_the_fixed_point_grid),
        cmocka_unit_test(test_texture_is_the_filter_within_float_rounding),
        cmocka_unit_test(test_texture_refuses_what_it_cannot_do),
        cmocka_unit_test(test_8bit_weights_need_the_cubic),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
