/* The renderer (SPEC §6) against geometry known in closed form: planes and spheres from
 * sampled linear and quadratic functions, the analytic signal's isosurface; PNG output. */
#include "testutil.h"

#include "common.h"
#include "jobs/render.h"
#include "catalogue/volume.h"

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


/* An ml lattice whose samples are replaced by fn at the sample positions. */
static rb_volume sampled(int n, double (*fn)(const double *p))
{
    rb_volume v;
    char spec[32];
    snprintf(spec, sizeof spec, "ml:n=%d", n);
    assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double p[3] = {rb_volume_coord(&v, 0, i), rb_volume_coord(&v, 1, j),
                               rb_volume_coord(&v, 2, k)};
                v.samples[((size_t)k * n + j) * n + i] = (float)fn(p);
            }
    return v;
}

static rb_pixel *render(rb_render_job *job)
{
    size_t count = (size_t)job->camera.width * job->camera.height;
    rb_pixel *px = malloc(count * sizeof *px);
    assert_non_null(px);
    assert_int_equal(rb_render(&tu_cl, job, px), RB_OK);
    return px;
}

static const double plane_g[3] = {0.1, -0.05, -0.3}; /* f = 0.5 + g . p */
static double plane(const double *p) { return 0.5 + plane_g[0] * p[0] + plane_g[1] * p[1] + plane_g[2] * p[2]; }

/* Tent and Catmull-Rom reproduce a linear function, so the isosurface f = 0.5 is the plane
 * g . p = 0: every hit inside |p| <= 0.5 lies at the analytic depth (within 1e-4 sample
 * spacing) with the analytic normal -g/|g|. */
static void test_linear_volume_hit_at_analytic_depth(void **state)
{
    (void)state;
    rb_volume v = sampled(16, plane);
    const char *filters[] = {"tent", "catmull-rom"};
    double gn = sqrt(plane_g[0] * plane_g[0] + plane_g[1] * plane_g[1] + plane_g[2] * plane_g[2]);
    for (size_t s = 0; s < RB_COUNT(filters); s++) {
        rb_filter f = tu_filter(filters[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_render_job job = {&recon, 0.5, rb_camera_default(), 0, NULL};
        job.camera.width = job.camera.height = 64;
        job.camera.zoom = 2;
        rb_pixel *px = render(&job);
        int checked = 0;
        for (int j = 0; j < 64; j++)
            for (int i = 0; i < 64; i++) {
                double o[3], d[3], p[3];
                const rb_pixel *q = &px[j * 64 + i];
                rb_render_ray(&job, i, j, o, d);
                /* plane: g . (o + t d) = 0 */
                double t = -(plane_g[0] * o[0] + plane_g[1] * o[1] + plane_g[2] * o[2]) /
                           (plane_g[0] * d[0] + plane_g[1] * d[1] + plane_g[2] * d[2]);
                for (int a = 0; a < 3; a++) p[a] = o[a] + t * d[a];
                if (fabs(p[0]) > 0.5 || fabs(p[1]) > 0.5 || fabs(p[2]) > 0.5) continue;
                assert_int_equal((int)q->kind, RB_HIT_SURFACE);
                tu_assert_close(q->t, t, 1e-4, v.spacing[0], filters[s]);
                /* float gradient: 64 cancelling terms of ~0.5 against a slope of 0.32 */
                for (int a = 0; a < 3; a++)
                    tu_assert_close(q->normal[a], -plane_g[a] / gn, 1e-4, 1, filters[s]);
                checked++;
            }
        assert_true(checked > 200);
        free(px);
        rb_reconstruction_release(&recon);
    }
    rb_volume_free(&v);
}

static double quadric(const double *p) { return 1 - (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

/* f = 1 - |p|^2, iso 0.64: a sphere of radius 0.6. Catmull-Rom reproduces quadratics; the
 * B-spline turns x^2 into x^2 + h^2/3 per axis, a constant shift: both keep normals radial. */
static void test_sphere_normals_are_radial(void **state)
{
    (void)state;
    rb_volume v = sampled(24, quadric);
    const char *filters[] = {"catmull-rom", "bspline"};
    for (size_t s = 0; s < RB_COUNT(filters); s++) {
        rb_filter f = tu_filter(filters[s]);
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_render_job job = {&recon, 0.64, rb_camera_default(), 0, NULL};
        job.camera.width = job.camera.height = 64;
        job.camera.zoom = 2;
        rb_pixel *px = render(&job);
        int hits = 0;
        for (int j = 0; j < 64; j++)
            for (int i = 0; i < 64; i++) {
                const rb_pixel *q = &px[j * 64 + i];
                if (q->kind != RB_HIT_SURFACE) continue;
                double o[3], d[3], p[3], len = 0, dot = 0;
                rb_render_ray(&job, i, j, o, d);
                for (int a = 0; a < 3; a++) p[a] = o[a] + q->t * d[a], len += p[a] * p[a];
                for (int a = 0; a < 3; a++) dot += q->normal[a] * p[a] / sqrt(len);
                if (dot < cos(TU_PI / 180)) fail_msg("%s: normal %.3f deg off radial", filters[s], acos(dot) * 180 / TU_PI);
                hits++;
            }
        assert_true(hits > 500);
        free(px);
        rb_reconstruction_release(&recon);
    }
    rb_volume_free(&v);
}

/* Every isosurface hit of the analytic render lies within the bisection's bracket of a
 * crossing of rho = 0.5 along its ray. */
static void test_exact_render_hits_lie_on_isosurface(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    rb_reconstruction recon = tu_reconstruction(&v, NULL, RB_EDGE_ZERO);
    rb_render_job job = {&recon, 0.5, rb_camera_default(), 0, NULL};
    job.camera.width = job.camera.height = 128;
    rb_pixel *px = render(&job);
    int hits = 0;
    for (int j = 0; j < 128; j++)
        for (int i = 0; i < 128; i++) {
            const rb_pixel *q = &px[j * 128 + i];
            if (q->kind != RB_HIT_SURFACE) continue;
            double o[3], d[3], g[3], side[2];
            rb_render_ray(&job, i, j, o, d);
            /* the bisection's bracket is below 1e-4 sample spacing (SPEC §6): the signal
             * crosses iso within that distance of the hit, float rounding of t aside */
            for (int k = 0; k < 2; k++) {
                double t = q->t + (k ? 1 : -1) * 1e-4 * v.spacing[0];
                side[k] = rb_volume_truth(&v, o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2], g) - 0.5;
            }
            if (!(side[0] < 0 && side[1] >= 0))
                fail_msg("pixel (%d,%d): no crossing within 1e-4 spacing of t = %.7g (%g, %g)",
                         i, j, q->t, side[0], side[1]);
            hits++;
        }
    assert_true(hits > 2000);
    free(px);
    rb_reconstruction_release(&recon);
}

static void test_png_reads_back(void **state)
{
    (void)state;
    rb_volume v;
    assert_int_equal(rb_volume_parse("ml", &v), RB_OK);
    rb_reconstruction recon = tu_reconstruction(&v, NULL, RB_EDGE_ZERO);
    rb_render_job job = {&recon, 0.5, rb_camera_default(), 0, NULL};
    job.camera.width = 40;
    job.camera.height = 30;
    rb_pixel *px = render(&job);
    unsigned char grey[40 * 30];
    rb_render_grey(px, 40 * 30, grey);
    char path[] = "/tmp/rb_test_pngXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(rb_render_write_png(path, &job, px), RB_OK);

    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    assert_int_equal(setjmp(png_jmpbuf(png)), 0);
    png_init_io(png, fp);
    png_read_info(png, info);
    assert_int_equal(png_get_image_width(png, info), 40);
    assert_int_equal(png_get_image_height(png, info), 30);
    assert_int_equal(png_get_bit_depth(png, info), 8);
    assert_int_equal(png_get_color_type(png, info), PNG_COLOR_TYPE_GRAY);
    png_textp text;
    int ntext = 0, seen = 0;
    png_get_text(png, info, &text, &ntext);
    for (int i = 0; i < ntext; i++) {
        if (strcmp(text[i].key, "filter") == 0) seen += strcmp(text[i].text, "exact") == 0;
        if (strcmp(text[i].key, "volume") == 0) seen += strncmp(text[i].text, "ml:n=40", 7) == 0;
        if (strcmp(text[i].key, "camera") == 0) seen += strstr(text[i].text, "azimuth=30") != NULL;
        if (strcmp(text[i].key, "Software") == 0) seen += strncmp(text[i].text, "reconbench ", 11) == 0;
    }
    assert_int_equal(seen, 4);
    unsigned char row[40];
    for (int y = 0; y < 30; y++) {
        png_read_row(png, row, NULL);
        assert_memory_equal(row, grey + y * 40, 40);
    }
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    unlink(path);
    free(px);
    rb_reconstruction_release(&recon);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_volume_hit_at_analytic_depth),
        cmocka_unit_test(test_sphere_normals_are_radial),
        cmocka_unit_test(test_exact_render_hits_lie_on_isosurface),
        cmocka_unit_test(test_png_reads_back),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
