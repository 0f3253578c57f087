/* Resampling onto a parallel lattice (SPEC §12): the separable O(r) path and the brute-force
 * O(r^3) path agree within 1e-6; both equal the host's double reconstruction at the output
 * points; an interpolating filter at scale 1 returns the samples; the NRRD file says what
 * the NRRD format says. */
#include "testutil.h"

#include "common.h"
#include "jobs/probe.h"
#include "jobs/resample.h"
#include "catalogue/volume.h"

#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>

static float *resample(const rb_resample_job *job, int method, size_t *count)
{
    int m[3];
    rb_resample_size(job, job->recon->volume->n, m);
    *count = (size_t)m[0] * m[1] * m[2];
    float *out = malloc(*count * sizeof *out);
    assert_non_null(out);
    assert_int_equal(rb_resample(&tu_cl, job, method, out), RB_OK);
    return out;
}

/* Separable against brute force, and both against rb_probe_host (double) at the output
 * points' world coordinates, for separable filters (asymmetric, prefiltered and wide ones
 * included), scales up and down, fractional offsets, both edge modes. */
static void test_separable_equals_brute_force_and_host(void **state)
{
    (void)state;
    /* 1e-6 with fp64 (the output is float); in float every tap's product and sum rounds: up to
     * 216 taps (wsinc:r=3) of float's 6e-8 on samples and weights of order 1 */
    double tol = tu_device_tol(1e-6, 216 * 6e-8);
    rb_volume v = tu_volume("ml:n=14");
    const char *specs[] = {"tent", "catmull-rom", "gauss", "wsinc:r=3", "passband:n=5,fm=0.3",
                           "cubic-prefiltered"};
    for (size_t s = 0; s < RB_COUNT(specs); s++)
        for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++) {
            rb_filter f = tu_filter(specs[s]);
            rb_reconstruction recon;
            assert_int_equal(rb_reconstruction_make(&recon, &v, &f, edge), RB_OK);
            rb_resample_job job = {&recon, {1.5, 2, 0.75}, {0.3, -0.25, 1.5}, {0, 0, 0}};
            int m[3];
            rb_resample_size(&job, v.n, m);
            assert_int_equal(m[0], 20); /* floor((13 - 0.3) 1.5) + 1 */
            assert_int_equal(m[1], 27);
            assert_int_equal(m[2], 9);
            size_t count;
            float *sep = resample(&job, RB_RESAMPLE_SEPARABLE, &count);
            float *brute = resample(&job, RB_RESAMPLE_BRUTE_FORCE, &count);
            double *xyz = malloc(count * 3 * sizeof *xyz), *host = malloc(count * 4 * sizeof *host);
            assert_true(xyz && host);
            for (size_t i = 0; i < count; i++) {
                size_t at[3] = {i % m[0], i / m[0] % m[1], i / ((size_t)m[0] * m[1])};
                for (int a = 0; a < 3; a++)
                    xyz[3 * i + a] = v.origin[a] + (job.offset[a] + at[a] / job.scale[a]) * v.spacing[a];
            }
            rb_probe_job probe = {.recon = &recon};
            rb_probe_host(&probe, xyz, count, host);
            for (size_t i = 0; i < count; i++) {
                tu_assert_close(sep[i], brute[i], tol, 1, specs[s]);
                tu_assert_close(sep[i], host[4 * i], tol, 1, specs[s]);
            }
            free(sep);
            free(brute);
            free(xyz);
            free(host);
            rb_reconstruction_release(&recon);
        }
    rb_volume_free(&v);
}

/* Scale 1, offset 0: interpolating filters give the samples back. */
static void test_identity_for_interpolating_filters(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=12");
    const char *specs[] = {"tent", "catmull-rom", "cubic-prefiltered"};
    for (size_t s = 0; s < RB_COUNT(specs); s++) {
        rb_filter f = tu_filter(specs[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_resample_job job = {&recon, {1, 1, 1}, {0, 0, 0}, {0, 0, 0}};
        size_t count;
        float *out = resample(&job, RB_RESAMPLE_SEPARABLE, &count);
        assert_int_equal(count, 12 * 12 * 12);
        for (size_t i = 0; i < count; i++) tu_assert_close(out[i], v.samples[i], 1e-6, 1, specs[s]);
        free(out);
        rb_reconstruction_release(&recon);
    }
    rb_volume_free(&v);
}

static void test_spherical_has_no_separable_path(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=8");
    rb_filter f = tu_filter("w3sinc:r=2");
    rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
    rb_resample_job job = {&recon, {1, 1, 1}, {0, 0, 0}, {0, 0, 0}};
    float out[8 * 8 * 8];
    assert_int_equal(rb_resample(&tu_cl, &job, RB_RESAMPLE_SEPARABLE, out), RB_ERR_INPUT);
    assert_int_equal(rb_resample(&tu_cl, &job, RB_RESAMPLE_BRUTE_FORCE, out), RB_OK);
    rb_volume_free(&v);
    rb_reconstruction_release(&recon);
}

/* The header's required fields (NRRD0004: magic, type, dimension, sizes, encoding; a blank
 * line), spacings and axis mins in world units, then exactly the samples, little-endian. */
static void test_nrrd_file(void **state)
{
    (void)state;
    rb_volume v = tu_volume("ml:n=10");
    rb_filter f = tu_filter("bspline");
    rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
    rb_resample_job job = {&recon, {2, 1, 0.5}, {0.5, 0, 0}, {5, 0, 3}};
    size_t count;
    float *out = resample(&job, RB_RESAMPLE_SEPARABLE, &count);
    assert_int_equal(count, 5 * 10 * 3);
    char path[] = "/tmp/reconbench-test-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(rb_resample_write_nrrd(path, &job, out), RB_OK);
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    char line[512];
    int sizes[3] = {0}, fields = 0;
    double spacing[3], mins[3];
    assert_non_null(fgets(line, sizeof line, fp));
    assert_string_equal(line, "NRRD0004\n");
    while (fgets(line, sizeof line, fp) && strcmp(line, "\n") != 0) {
        if (line[0] == '#') continue;
        fields += strcmp(line, "type: float\n") == 0 || strcmp(line, "dimension: 3\n") == 0 ||
                  strcmp(line, "endian: little\n") == 0 || strcmp(line, "encoding: raw\n") == 0;
        fields += sscanf(line, "sizes: %d %d %d", &sizes[0], &sizes[1], &sizes[2]) == 3;
        fields += sscanf(line, "spacings: %lf %lf %lf", &spacing[0], &spacing[1], &spacing[2]) == 3;
        fields += sscanf(line, "axis mins: %lf %lf %lf", &mins[0], &mins[1], &mins[2]) == 3;
    }
    assert_int_equal(fields, 7);
    assert_int_equal(sizes[0], 5);
    assert_int_equal(sizes[1], 10);
    assert_int_equal(sizes[2], 3);
    tu_assert_close(spacing[0], 0.1, 1e-15, 1, "spacing x");  /* 0.2 / 2 */
    tu_assert_close(spacing[2], 0.4, 1e-15, 1, "spacing z");  /* 0.2 / 0.5 */
    tu_assert_close(mins[0], -0.8, 1e-15, 1, "axis min x");   /* -0.9 + 0.5 * 0.2 */
    tu_assert_close(mins[1], -0.9, 1e-15, 1, "axis min y");
    for (size_t i = 0; i < count; i++) {
        unsigned char b[4];
        assert_int_equal(fread(b, 1, 4, fp), 4);
        uint32_t bits = b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
        float value;
        memcpy(&value, &bits, 4);
        assert_true(value == out[i]);
    }
    assert_int_equal(fgetc(fp), EOF);
    fclose(fp);
    unlink(path);
    free(out);
    rb_volume_free(&v);
    rb_reconstruction_release(&recon);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_separable_equals_brute_force_and_host),
        cmocka_unit_test(test_identity_for_interpolating_filters),
        cmocka_unit_test(test_spherical_has_no_separable_path),
        cmocka_unit_test(test_nrrd_file),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
