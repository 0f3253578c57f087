/* The probe (SPEC §9): reconstruction on host and device against an independent brute-force
 * convolution, interpolation and reproduction properties, exact gradients. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/storage.h"
#include "jobs/probe.h"
#include "rng.h"
#include "catalogue/volume.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const specs[] = {
    "tent", "bspline", "catmull-rom", "mitchell", "cubic:B=0.5,C=0.85", "gauss",
    "gauss:sigma=0.75,r=2.5", "cosbell", "wsinc", "wsinc:r=4.78", "rcosbell", "w3sinc",
    "w3sinc:r=3,form=printed", "passband:n=5,fm=0.3", "passband:n=9,fm=0.4,offsets=100",
    "bspline:n=2", "bspline:n=5", "spline36", "sinc:r=3,norm=sum", "sinc:r=2.5,window=blackman",
    "sinc:r=4,window=kaiser,alpha=5,norm=sum",
};


static int clampi(int k, int n) { return k < 0 ? 0 : (k >= n ? n - 1 : k); }

/* f(u) = sum over samples k of s[k] h(u - k), straight from the definition (paper §2): every
 * sample of the lattice for the zero edge; for clamp every k of a 17^3 window (radius <= 7)
 * with the index clamped. Nothing shared with reconstruct.h but the 3D filter value. */
static double brute_force(const rb_filter *f, const rb_volume *v, int edge, const double *p,
                          double *grad)
{
    double u[3], sum = 0;
    int lo[3], hi[3];
    for (int a = 0; a < 3; a++) {
        u[a] = (p[a] - v->origin[a]) / v->spacing[a];
        lo[a] = edge == RB_EDGE_ZERO ? 0 : (int)floor(u[a]) - 8;
        hi[a] = edge == RB_EDGE_ZERO ? v->n[a] - 1 : (int)floor(u[a]) + 8;
        grad[a] = 0;
    }
    for (int k = lo[2]; k <= hi[2]; k++)
        for (int j = lo[1]; j <= hi[1]; j++)
            for (int i = lo[0]; i <= hi[0]; i++) {
                double g[3];
                double h = rb_filter_value3(f, u[0] - i, u[1] - j, u[2] - k, g);
                if (h == 0 && g[0] == 0 && g[1] == 0 && g[2] == 0) continue;
                double s = v->samples[((size_t)clampi(k, v->n[2]) * v->n[1] + clampi(j, v->n[1])) *
                                          v->n[0] + clampi(i, v->n[0])];
                sum += s * h;
                for (int a = 0; a < 3; a++) grad[a] += s * g[a] / v->spacing[a];
            }
    return sum;
}

/* A tabled profile's derivative jumps at every panel (the pass-band table's rows, 1/J
 * apart): within float rounding of such a break the device and the host may take either
 * side, so there only values are compared. */
static int near_break(const rb_filter *f, const rb_volume *v, const double *p)
{
    double panel = rb_filter_breaks(f).period;
    for (int a = 0; a < 3 && panel < 1; a++) {
        double u = (p[a] - v->origin[a]) / v->spacing[a] / panel;
        if (fabs(u - round(u)) < 1e-2) return 1;
    }
    return 0;
}

static double *random_points(int count, double lo, double hi, unsigned long long seed)
{
    double *xyz = malloc(3 * count * sizeof(double));
    assert_non_null(xyz);
    rb_rng rng = {seed};
    for (int i = 0; i < 3 * count; i++) xyz[i] = rb_rng_uniform(&rng, lo, hi);
    return xyz;
}

/* Host reference (double) within 1e-11 and device (float) within 1e-5 of the brute force, in
 * both edge modes, at points inside and outside the lattice. Value scale 1 (samples in
 * [0, 1]); gradient scale: the largest gradient seen. */
static void test_probe_matches_brute_force_convolution(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=12");
    const int count = 40;
    double *xyz = random_points(count, -1.3, 1.3, 21), host[4 * count], want[4 * count];
    float dev[4 * count];
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++) {
            rb_reconstruction recon = tu_reconstruction(&v, &f, edge);
            rb_probe_job job = {.recon = &recon};
            rb_probe_host(&job, xyz, count, host);
            assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
            double gscale = 1;
            for (int i = 0; i < count; i++) {
                want[4 * i] = brute_force(&f, &v, edge, xyz + 3 * i, want + 4 * i + 1);
                for (int a = 1; a < 4; a++) gscale = fmax(gscale, fabs(want[4 * i + a]));
            }
            for (int i = 0; i < 4 * count; i++) {
                double scale = i % 4 ? gscale : 1;
                tu_assert_close(host[i], want[i], 1e-11, scale, specs[s]);
                if (i % 4 && near_break(&f, &v, xyz + 3 * (i / 4))) continue;
                tu_assert_close(dev[i], want[i], 1e-5, scale, specs[s]);
            }
            rb_reconstruction_release(&recon);
        }
    }
    free(xyz);
    rb_volume_free(&v);
}

/* 10^4 random points of the paper's 40^3 volume: device within 1e-5 of the host reference,
 * relative to the signal's range (1) and to the largest gradient. */
static void test_device_matches_host_at_random_points(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml");
    const int count = 10000;
    double *xyz = random_points(count, -1, 1, 33), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    assert_non_null(host);
    assert_non_null(dev);
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon};
        rb_probe_host(&job, xyz, count, host);
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
        double gscale = 0;
        for (int i = 0; i < 4 * count; i++) gscale = fmax(gscale, i % 4 ? fabs(host[i]) : 0);
        for (int i = 0; i < 4 * count; i++)
            if (!(i % 4 && near_break(&f, &v, xyz + 3 * (i / 4))))
                tu_assert_close(dev[i], host[i], 1e-5, i % 4 ? gscale : 1, specs[s]);
        rb_reconstruction_release(&recon);
    }
    free(xyz);
    free(host);
    free(dev);
    rb_volume_free(&v);
}

/* The value-only kernel gives the values of the full one (same formulas, gradient folded
 * away). */
static void test_value_only_probe_matches_full_probe(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml");
    const int count = 2000;
    double *xyz = random_points(count, -1, 1, 5);
    float full[4 * count], value[count];
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon};
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, full), RB_OK);
        job.value_only = 1;
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, value), RB_OK);
        for (int i = 0; i < count; i++) tu_assert_close(value[i], full[4 * i], 1e-6, 1, specs[s]);
        rb_reconstruction_release(&recon);
    }
    free(xyz);
    rb_volume_free(&v);
}

/* Tent and Catmull-Rom are interpolating (h(0) = 1, h(k) = 0): at every lattice point the
 * reconstruction is the sample, edges included. */
static void test_interpolating_filters_reproduce_samples(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=10");
    const char *interpolating[] = {"tent", "catmull-rom"};
    int count = 10 * 10 * 10;
    double *xyz = malloc(3 * count * sizeof(double)), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    for (int i = 0; i < count; i++) {
        int idx[3] = {i % 10, i / 10 % 10, i / 100};
        for (int a = 0; a < 3; a++) xyz[3 * i + a] = rb_volume_coord(&v, a, idx[a]);
    }
    for (size_t s = 0; s < RB_COUNT(interpolating); s++) {
        rb_filter f = tu_filter(interpolating[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon};
        rb_probe_host(&job, xyz, count, host);
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
        for (int i = 0; i < count; i++) {
            tu_assert_close(host[4 * i], v.samples[i], 1e-12, 1, interpolating[s]);
            tu_assert_close(dev[4 * i], v.samples[i], 1e-6, 1, interpolating[s]);
        }
        rb_reconstruction_release(&recon);
    }
    free(xyz);
    free(host);
    free(dev);
    rb_volume_free(&v);
}

/* cubic-prefiltered reconstructs every sample of ml:n=10 (edges included: the prefilter
 * solves the system of the edge mode), on host and device. */
static void check_cubic_prefiltered_interpolates(int edge, const char *what)
{
    rb_filter f = tu_filter("cubic-prefiltered");
    rb_volume v = tu_volume("ml:n=10");
    int count = 10 * 10 * 10;
    double *xyz = malloc(3 * count * sizeof(double)), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    assert_true(xyz && host && dev);
    for (int i = 0; i < count; i++) {
        int idx[3] = {i % 10, i / 10 % 10, i / 100};
        for (int a = 0; a < 3; a++) xyz[3 * i + a] = rb_volume_coord(&v, a, idx[a]);
    }
    rb_reconstruction recon;
    assert_int_equal(rb_reconstruction_make(&recon, &v, &f, edge), RB_OK);
    rb_probe_job job = {.recon = &recon};
    rb_probe_host(&job, xyz, count, host);
    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
    for (int i = 0; i < count; i++) {
        tu_assert_close(host[4 * i], v.samples[i], 2e-6, 1, what);
        tu_assert_close(dev[4 * i], v.samples[i], 2e-6, 1, what);
    }
    rb_reconstruction_release(&recon);
    rb_volume_free(&v);
    free(xyz);
    free(host);
    free(dev);
}

/* cubic-prefiltered: B-spline reconstruction of the prefiltered coefficients interpolates
 * every sample (edges included: the prefilter solves for the zero edge), on host and device;
 * and away from the edges it is the convolution of the samples themselves with the cardinal
 * spline, the filter its metrics are computed from (the edge's effect decays as |sqrt 3 - 2|^d,
 * below 1e-7 at d >= 13 samples). */
static void test_cubic_prefiltered_interpolates_and_is_the_cardinal_spline(void **state)
{
    (void)state;
    check_cubic_prefiltered_interpolates(RB_EDGE_ZERO, "cubic-prefiltered at a sample");
    rb_filter f = tu_filter("cubic-prefiltered");
    rb_volume v = tu_volume("ml:n=32");
    const int inner = 8;
    double p[3 * inner], host[4 * inner], want[4];
    rb_rng rng = {77};
    for (int i = 0; i < 3 * inner; i++) /* lattice u in [13, 18] */
        p[i] = rb_volume_coord(&v, i % 3, 13) + rb_rng_uniform(&rng, 0, 5) * v.spacing[i % 3];
    rb_reconstruction recon;
    assert_int_equal(rb_reconstruction_make(&recon, &v, &f, RB_EDGE_ZERO), RB_OK);
    rb_probe_job job = {.recon = &recon};
    rb_probe_host(&job, p, inner, host);
    for (int i = 0; i < inner; i++) {
        want[0] = brute_force(&f, &v, RB_EDGE_ZERO, p + 3 * i, want + 1);
        tu_assert_close(host[4 * i], want[0], 1e-6, 1, "cubic-prefiltered against the cardinal spline");
        for (int a = 1; a < 4; a++)
            tu_assert_close(host[4 * i + a], want[a], 1e-6, 40, "... its gradient");
    }
    rb_volume_free(&v);
    rb_reconstruction_release(&recon);
}

/* With the clamp edge the prefilter solves the clamped system, so the B-spline of the
 * coefficients, read with the clamp edge, still interpolates every sample, edges included. */
static void test_cubic_prefiltered_interpolates_with_clamp_edge(void **state)
{
    (void)state;
    check_cubic_prefiltered_interpolates(RB_EDGE_CLAMP, "clamp edge, at a sample");
}

/* Samples of a linear function: tent, B-spline and Catmull-Rom reproduce it (and its constant
 * gradient) wherever the support stays inside the lattice (polynomial reproduction of degree
 * 1: sum_k k h(u - k) = u for these symmetric partitions of unity). */
static void test_linear_function_reproduced(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=12");
    const double c[4] = {0.3, 0.2, -0.1, 0.05}; /* s = c0 + c1 i + c2 j + c3 k */
    for (int k = 0; k < 12; k++)
        for (int j = 0; j < 12; j++)
            for (int i = 0; i < 12; i++)
                v.samples[(k * 12 + j) * 12 + i] = (float)(c[0] + c[1] * i + c[2] * j + c[3] * k);
    const char *filters[] = {"tent", "bspline", "catmull-rom"};
    const int count = 200;
    /* lattice positions 2.5 .. 8.5 keep radius-2 supports (and those at +-1/2 sample) off the
     * edge samples, where the lattice gradient's differences meet the zero edge */
    double lo = rb_volume_coord(&v, 0, 0) + 2.5 * v.spacing[0], hi = lo + 6 * v.spacing[0];
    double *xyz = random_points(count, lo, hi, 9), out[4 * count];
    float dev[4 * count];
    for (size_t s = 0; s < 3 * RB_COUNT(filters); s++) {
        rb_filter f = tu_filter(filters[s / 3]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        /* every gradient mode: central differences of a linear function are exact */
        assert_int_equal(rb_reconstruction_set_gradient(&recon, (int)(s % 3)), RB_OK);
        rb_probe_job job = {.recon = &recon};
        rb_probe_host(&job, xyz, count, out);
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
        for (int i = 0; i < count; i++) {
            double want = c[0];
            for (int a = 0; a < 3; a++)
                want += c[a + 1] * (xyz[3 * i + a] - v.origin[a]) / v.spacing[a];
            /* samples are float: they carry ~1e-7 of rounding */
            tu_assert_close(out[4 * i], want, 1e-6, 1, filters[s / 3]);
            tu_assert_close(dev[4 * i], want, 1e-5, 1, filters[s / 3]);
            for (int a = 0; a < 3; a++) {
                tu_assert_close(out[4 * i + 1 + a], c[a + 1] / v.spacing[a], 1e-6, 1, filters[s / 3]);
                tu_assert_close(dev[4 * i + 1 + a], c[a + 1] / v.spacing[a], 1e-4, 1, filters[s / 3]);
            }
        }
        rb_reconstruction_release(&recon);
    }
    free(xyz);
    rb_volume_free(&v);
}

/* The reconstruction's gradient is the derivative of its value: central differences of the
 * host reference at points away from the kinks (integers, and radius offsets of truncated
 * profiles). */
static void test_gradient_is_derivative_of_value(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=16");
    rb_rng rng = {17};
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon};
        for (int t = 0; t < 200; t++) {
            double p[3], out[4], plus[4], minus[4], h = 1e-6;
            int ok = 1;
            for (int a = 0; a < 3; a++) {
                p[a] = rb_rng_uniform(&rng, -0.8, 0.8);
                double u = (p[a] - v.origin[a]) / v.spacing[a];
                for (int sign = -1; sign <= 1; sign++) {
                    double e = u + sign * f.radius;
                    ok &= fabs(e - round(e)) > 1e-3;
                }
            }
            if (!ok) continue;
            rb_probe_host(&job, p, 1, out);
            for (int a = 0; a < 3; a++) {
                double q[3] = {p[0], p[1], p[2]}, r[3] = {p[0], p[1], p[2]};
                q[a] += h;
                r[a] -= h;
                rb_probe_host(&job, q, 1, plus);
                rb_probe_host(&job, r, 1, minus);
                tu_assert_close(out[1 + a], (plus[0] - minus[0]) / (2 * h), 1e-5, 50, specs[s]);
            }
        }
        rb_reconstruction_release(&recon);
    }
    rb_volume_free(&v);
}

/* --device-type stored: a u16 or u8 volume read as its integers (lo + step q on the device)
 * gives what the float kernels give on the decoded samples, within float rounding of the
 * decoding: the same formulas on the same numbers. Separable filters (points as lanes) and a
 * spherical one (rows of taps), both edges, value and gradient and value only. */
static void test_stored_samples_read_as_floats_would_be(void **state)
{
    (void)state;
    static const char *const stored_specs[] = {"tent", "catmull-rom", "bspline:n=5", "w3sinc:r=2"};
    const int count = 3000;
    double *xyz = random_points(count, -1.2, 1.2, 41);
    float *floats = malloc(4 * count * sizeof(float)), *ints = malloc(4 * count * sizeof(float));
    for (int bits = 8; bits <= 16; bits += 8) {
        rb_volume v = tu_volume("ml:n=20");
        rb_storage storage = {bits == 8 ? RB_STORE_U8 : RB_STORE_U16, 0};
        double stored_bits;
        assert_int_equal(rb_storage_apply(&storage, v.samples, v.n, 1, &stored_bits), RB_OK);
        for (size_t s = 0; s < RB_COUNT(stored_specs); s++)
            for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++)
                for (int value_only = 0; value_only <= 1; value_only++) {
                    rb_filter f = tu_filter(stored_specs[s]);
                    rb_reconstruction recon = tu_reconstruction(&v, &f, edge);
                    rb_probe_job job = {.recon = &recon, .value_only = value_only};
                    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, floats),
                                     RB_OK);
                    assert_int_equal(rb_reconstruction_set_stored(&recon, bits), RB_OK);
                    assert_int_equal(recon.stored_bits, bits);
                    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, ints), RB_OK);
                    for (int i = 0; i < (value_only ? 1 : 4) * count; i++)
                        tu_assert_close(ints[i], floats[i], 2e-6, i % 4 && !value_only ? 40 : 1,
                                        stored_specs[s]);
                    rb_reconstruction_release(&recon);
                }
        /* samples that are not on the grid are refused */
        rb_filter f = tu_filter("tent");
        v.samples[7] += 0.3f * (float)(1.0 / ((1 << bits) - 1));
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        assert_int_equal(rb_reconstruction_set_stored(&recon, bits), RB_ERR_INPUT);
        rb_reconstruction_release(&recon);
        rb_volume_free(&v);
    }
    free(xyz);
    free(floats);
    free(ints);
}

/* The box (bspline:n=0) exactly halfway between samples, u = k + 1/2 on every axis: its
 * support is half-open, [-1/2, 1/2) in u - k, so sample k + 1 alone counts, with weight 1
 * (the weights sum to 1: a constant volume reconstructs as the constant), on the host and on
 * the device alike. n = 8: spacing 1/4, sample i at -7/8 + i/4, the points exact in float. */
static void test_box_takes_one_sample_halfway(void **state)
{
    (void)state;
    const int n = 8, count = (n - 1) * (n - 1) * (n - 1);
    rb_filter f = tu_filter("bspline:n=0");
    for (int k = 0; k + 1 < n; k++) {
        rb_axis a;
        rb_axis_taps(&f, k + 0.5, n, RB_EDGE_ZERO, &a);
        double sum = 0;
        for (int t = 0; t < a.count; t++) {
            sum += a.w[t];
            if (a.w[t] != 0) assert_int_equal(a.index[t], k + 1);
        }
        assert_true(sum == 1);
    }
    rb_volume v = tu_volume("ml:n=8"), flat = tu_volume("ml:n=8");
    for (int i = 0; i < n * n * n; i++) flat.samples[i] = 0.375f;
    double *xyz = malloc(3 * count * sizeof(double)), *host = malloc(4 * count * sizeof(double));
    float *dev = malloc(4 * count * sizeof(float));
    assert_true(xyz && host && dev);
    for (int i = 0; i < count; i++) { /* halfway between samples k and k + 1 of each axis */
        int k[3] = {i % (n - 1), i / (n - 1) % (n - 1), i / ((n - 1) * (n - 1))};
        for (int a = 0; a < 3; a++) xyz[3 * i + a] = -1 + (k[a] + 1) / 4.0;
    }
    const rb_volume *vols[] = {&flat, &v};
    for (int s = 0; s < 2; s++) {
        rb_reconstruction recon = tu_reconstruction(vols[s], &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon};
        rb_probe_host(&job, xyz, count, host);
        assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
        for (int i = 0; i < count; i++) {
            int k[3] = {i % (n - 1), i / (n - 1) % (n - 1), i / ((n - 1) * (n - 1))};
            double want = vols[s]->samples[((k[2] + 1) * n + k[1] + 1) * n + k[0] + 1];
            tu_assert_close(host[4 * i], want, 0, 1, "box, host");
            tu_assert_close(dev[4 * i], want, 0, 1, "box, device");
        }
        rb_reconstruction_release(&recon);
    }
    free(xyz);
    free(host);
    free(dev);
    rb_volume_free(&v);
    rb_volume_free(&flat);
}

/* --filter exact evaluates the analytic signal: device (float) against the formula. */
static void test_exact_probe_is_the_signal(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml");
    const int count = 1000;
    double *xyz = random_points(count, -1, 1, 3), want[4];
    float dev[4 * count];
    rb_reconstruction recon = tu_reconstruction(&v, NULL, RB_EDGE_ZERO);
    rb_probe_job job = {.recon = &recon};
    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
    for (int i = 0; i < count; i++) {
        want[0] = rb_volume_truth(&v, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], want + 1);
        for (int c = 0; c < 4; c++) tu_assert_close(dev[4 * i + c], want[c], 1e-5, c ? 30 : 1, "exact");
    }
    free(xyz);
    rb_volume_free(&v);
    rb_reconstruction_release(&recon);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_probe_matches_brute_force_convolution),
        cmocka_unit_test(test_device_matches_host_at_random_points),
        cmocka_unit_test(test_value_only_probe_matches_full_probe),
        cmocka_unit_test(test_interpolating_filters_reproduce_samples),
        cmocka_unit_test(test_cubic_prefiltered_interpolates_and_is_the_cardinal_spline),
        cmocka_unit_test(test_cubic_prefiltered_interpolates_with_clamp_edge),
        cmocka_unit_test(test_linear_function_reproduced),
        cmocka_unit_test(test_gradient_is_derivative_of_value),
        cmocka_unit_test(test_stored_samples_read_as_floats_would_be),
        cmocka_unit_test(test_exact_probe_is_the_signal),
        cmocka_unit_test(test_box_takes_one_sample_halfway),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
