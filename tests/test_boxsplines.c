/* Box splines by de Boor's recurrence (catalogue/boxspline.h) against what box splines are by
 * definition and the facts SPEC §17 states: the convolution M_{Xi u xi}(x) = integral of M_Xi
 * along xi, by quadrature here; partition of unity over the lattice the directions generate;
 * the linear BCC box spline interpolates; linear functions reproduced; the gradient the
 * derivative of the value. The lattice families' weights (their polynomial pieces) and their
 * reconstructions on host and device against sums of the recurrence over the volume. */
#include "testutil.h"

#include "common.h"
#include "rng.h"
#include "catalogue/boxspline.h"
#include "catalogue/catalogue.h"
#include "catalogue/lattice.h"
#include "jobs/probe.h"
#include "kernels/boxsplines.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
        tu_assert_close(rb_box_bcc_linear(u[0], u[1], u[2], NULL, g), want, 1e-14, 1, "value");
        for (int a = 0; a < 3; a++) /* d/du = H d/dx */
            tu_assert_close(g[a], want_g[a] * H / density, 1e-12, 1, "gradient");
    }
}

/* The box spline of a lattice family in units of h: its directions scaled from H to 1. */
static rb_box family_box(const char *family)
{
    rb_box b = strcmp(family, "fcc-six") == 0 ? fcc_box() : bcc_box(strcmp(family, "bcc-quintic") == 0);
    for (int i = 0; i < b.n; i++)
        for (int a = 0; a < 3; a++) b.xi[i][a] /= H;
    return b;
}

/* A lattice family as a box spline M (integral 1) convolved with discrete taps c_t at d_t (units
 * of h): sum_t c_t M(x - d_t). The box-spline families one tap; bcc-trilinear (Domonkos &
 * Csébfalvi 2010) the lattice of spacing 1/2 of which BCC is a quarter, each missing point the
 * mean of its two BCC neighbours along an axis, interpolated by the tensor tent of half width
 * 1/2 (the box spline of e_a / 2, each twice): taps 1/4 at 0 and 1/8 at +-e_a / 2;
 * fcc-trilinear the same on the fine lattice of which FCC is a half, each missing point the mean
 * of its six FCC neighbours. */
typedef struct {
    rb_box box;
    int taps;
    double d[9][3], c[9];
} dc_spline;

static dc_spline family_spline(const char *family)
{
    dc_spline s = {family_box(family), 1, {{0, 0, 0}}, {1}};
    int fcc = strcmp(family, "fcc-trilinear") == 0;
    if (fcc || strcmp(family, "bcc-trilinear") == 0) {
        /* FCC a half of the fine lattice, its missing points the mean of six: 1/2 and 1/12 */
        s.box = (rb_box){6, {{0.5, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0.5, 0}, {0, 0, 0.5}, {0, 0, 0.5}}};
        s.taps = 7, s.c[0] = fcc ? 0.5 : 0.25;
        for (int t = 1; t < 7; t++) s.d[t][(t - 1) / 2] = t % 2 ? 0.5 : -0.5, s.c[t] = fcc ? 1.0 / 12 : 0.125;
    }
    if (strcmp(family, "bcc-cubic") == 0) { /* the tricubic B-spline: e_a four times each; 7/3 at
                                               0, -1/6 at the 8 nearest BCC points */
        s.box.n = 12;
        for (int i = 0; i < 12; i++)
            for (int a = 0; a < 3; a++) s.box.xi[i][a] = a == i / 4;
        s.taps = 9, s.c[0] = 7.0 / 3;
        for (int t = 1; t < 9; t++)
            for (int a = 0; a < 3; a++) s.d[t][a] = ((t - 1) >> a) & 1 ? 0.5 : -0.5, s.c[t] = -1.0 / 6;
    }
    return s;
}

static double spline_value(const dc_spline *s, const double *x, double *grad)
{
    double sum = 0, g[3];
    grad[0] = grad[1] = grad[2] = 0;
    for (int t = 0; t < s->taps; t++) {
        double e[3] = {x[0] - s->d[t][0], x[1] - s->d[t][1], x[2] - s->d[t][2]};
        sum += s->c[t] * rb_box_value(&s->box, e, g);
        for (int a = 0; a < 3; a++) grad[a] += s->c[t] * g[a];
    }
    return sum;
}

static const char *const lattice_families[] = {"bcc-linear", "bcc-trilinear", "bcc-quintic",
                                               "bcc-cubic", "fcc-trilinear", "fcc-six"};

/* Each lattice family's weight (its closed form or its pieces) is the recurrence over the
 * lattice's density (units of h), value within 1e-12 and gradient within 1e-10, at random
 * points of its reach and beyond and at points on the mirror planes of the cube's symmetries
 * (x_i = 0, x_i = +-x_j), where the pieces' cell of a sorted |x| is decided. */
static void test_family_weights_are_the_recurrence(void **state)
{
    (void)state;
    rb_rng rng = {17};
    for (size_t w = 0; w < RB_COUNT(lattice_families); w++) {
        rb_filter f = tu_filter(lattice_families[w]);
        dc_spline b = family_spline(lattice_families[w]);
        double density = rb_lattice_cosets(rb_family_lattice(f.family)), reach = f.radius + 0.3;
        for (int t = 0; t < 3000; t++) {
            double x[3], g[3], want_g[3];
            for (int a = 0; a < 3; a++) x[a] = rb_rng_uniform(&rng, -reach, reach);
            int mirror = t % 4; /* 1: x = y; 2: y = -z; 3: x = 0 */
            if (mirror == 1) x[1] = x[0];
            if (mirror == 2) x[2] = -x[1];
            if (mirror == 3) x[0] = 0;
            double want = spline_value(&b, x, want_g) / density;
            tu_assert_close(rb_box_weight(&f, x[0], x[1], x[2], g), want, 1e-12, 1, lattice_families[w]);
            if (mirror && (strcmp(lattice_families[w], "bcc-linear") == 0 ||
                           strstr(lattice_families[w], "trilinear")))
                continue; /* C0 there */
            for (int a = 0; a < 3; a++)
                tu_assert_close(g[a], want_g[a] / density, 1e-10, 1, lattice_families[w]);
        }
    }
}

static int clamp_index(int k, int n) { return k < 0 ? 0 : k >= n ? n - 1 : k; }

/* The reconstruction at world point p by its definition: over every coset and every sample
 * index within 4 of p (the zero edge: only those of the volume; clamp: the index clamped into
 * it, the sample's place not), the sample times the recurrence at the offset over the density.
 * Nothing of rb_reconstruct_box but the volume's own sample positions. */
static double brute_force(const dc_spline *b, const rb_volume *v, int edge, const double *p,
                          double *grad)
{
    int cosets = rb_lattice_cosets(v->lattice_kind);
    double h = v->spacing[0], sum = 0;
    grad[0] = grad[1] = grad[2] = 0;
    for (int c = 0; c < cosets; c++) {
        int near[3];
        for (int a = 0; a < 3; a++) near[a] = (int)floor((p[a] - v->origin[a]) / h);
        for (int k = near[2] - 4; k <= near[2] + 4; k++)
            for (int j = near[1] - 4; j <= near[1] + 4; j++)
                for (int i = near[0] - 4; i <= near[0] + 4; i++) {
                    int index[3] = {i, j, k}, inside = 1;
                    double x[3], e[3], g[3];
                    for (int a = 0; a < 3; a++) inside &= index[a] >= 0 && index[a] < v->n[a];
                    if (edge == RB_EDGE_ZERO && !inside) continue;
                    rb_lattice_point(v->lattice_kind, h, v->origin, c, i, j, k, x);
                    for (int a = 0; a < 3; a++) e[a] = (p[a] - x[a]) / h;
                    double m = spline_value(b, e, g) / cosets;
                    if (m == 0 && g[0] == 0 && g[1] == 0 && g[2] == 0) continue;
                    size_t at = (size_t)c * v->n[0] * v->n[1] * v->n[2] +
                                ((size_t)clamp_index(k, v->n[2]) * v->n[1] + clamp_index(j, v->n[1])) * v->n[0] +
                                clamp_index(i, v->n[0]);
                    sum += v->samples[at] * m;
                    for (int a = 0; a < 3; a++) grad[a] += v->samples[at] * g[a] / cosets / h;
                }
    }
    return sum;
}

/* The probe of each lattice family on its lattice's ML volume, in both edge modes, at points
 * inside and beyond the box: the host reference within 1e-11 of the brute-force sum and the
 * device (float) within 1e-5; gradients relative to the largest. */
static void test_lattice_probe_is_the_brute_force_sum(void **state)
{
    (void)state;
    enum { COUNT = 30 };
    for (size_t w = 0; w < RB_COUNT(lattice_families); w++) {
        rb_filter f = tu_filter(lattice_families[w]);
        dc_spline b = family_spline(lattice_families[w]);
        rb_volume v = tu_volume(rb_family_lattice(f.family) == RB_LATTICE_BCC ? "ml:n=7,lattice=bcc"
                                                                         : "ml:n=6,lattice=fcc");
        rb_rng rng = {23};
        double xyz[3 * COUNT], host[4 * COUNT], want[4 * COUNT];
        float dev[4 * COUNT];
        for (int i = 0; i < 3 * COUNT; i++) xyz[i] = rb_rng_uniform(&rng, -1.3, 1.3);
        for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++) {
            rb_reconstruction recon = tu_reconstruction(&v, &f, edge);
            rb_probe_job job = {.recon = &recon};
            rb_probe_host(&job, xyz, COUNT, host);
            assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, COUNT, dev), RB_OK);
            double gscale = 1;
            for (int i = 0; i < COUNT; i++) {
                want[4 * i] = brute_force(&b, &v, edge, xyz + 3 * i, want + 4 * i + 1);
                for (int a = 1; a < 4; a++) gscale = fmax(gscale, fabs(want[4 * i + a]));
            }
            for (int i = 0; i < 4 * COUNT; i++) {
                tu_assert_close(host[i], want[i], 1e-11, i % 4 ? gscale : 1, lattice_families[w]);
                tu_assert_close(dev[i], want[i], 1e-5, i % 4 ? gscale : 1, lattice_families[w]);
            }
            rb_reconstruction_release(&recon);
        }
        rb_volume_free(&v);
    }
}

/* A field sampled into a volume and its gradient. */
typedef double (*field_fn)(const double *p, double *grad);

static double linear_field(const double *p, double *grad)
{
    grad[0] = 0.2, grad[1] = -0.1, grad[2] = 0.05;
    return 0.3 + 0.2 * p[0] - 0.1 * p[1] + 0.05 * p[2];
}

/* A cubic polynomial and its gradient: every monomial of degree 3 or less in play. */
static double cubic_field(const double *p, double *grad)
{
    double x = p[0], y = p[1], z = p[2];
    grad[0] = 0.3 + 0.8 * x + 0.25 * y + 0.5 * y * z + 0.9 * x * x;
    grad[1] = -0.2 + 0.25 * x - 0.6 * y + 0.5 * x * z - 0.4 * y * z;
    grad[2] = 0.1 + 0.2 * z + 0.5 * x * y - 0.2 * y * y;
    return 1 + 0.3 * x - 0.2 * y + 0.1 * z + 0.4 * x * x + 0.25 * x * y - 0.3 * y * y + 0.1 * z * z +
           0.5 * x * y * z + 0.3 * x * x * x - 0.2 * y * y * z;
}

/* The filter reconstructs the field from its samples on the volume's own points (as floats),
 * where the support stays inside, at 100 seeded points: value and gradient within tol = {host
 * value, host gradient, device value, device gradient}. */
static void check_reproduces(const char *spec, const char *volume, field_fn field, const double tol[4])
{
    enum { COUNT = 100 };
    rb_filter f = tu_filter(spec);
    rb_volume v = tu_volume(volume);
    for (size_t i = 0; i < rb_volume_count(&v); i++) {
        double x[3], g[3];
        rb_volume_point(&v, i, x);
        v.samples[i] = (float)field(x, g);
    }
    rb_rng rng = {31};
    double xyz[3 * COUNT], host[4 * COUNT], inner = 1 - 4 * v.spacing[0];
    float dev[4 * COUNT];
    for (int i = 0; i < 3 * COUNT; i++) xyz[i] = rb_rng_uniform(&rng, -inner, inner);
    rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
    rb_probe_job job = {.recon = &recon};
    rb_probe_host(&job, xyz, COUNT, host);
    assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, COUNT, dev), RB_OK);
    for (int i = 0; i < COUNT; i++) {
        double g[3], want = field(xyz + 3 * i, g);
        tu_assert_close(host[4 * i], want, tol[0], 1, spec);
        tu_assert_close(dev[4 * i], want, tol[2], 1, spec);
        for (int a = 0; a < 3; a++) {
            tu_assert_close(host[4 * i + 1 + a], g[a], tol[1], 1, spec);
            tu_assert_close(dev[4 * i + 1 + a], g[a], tol[3], 1, spec);
        }
    }
    rb_reconstruction_release(&recon);
    rb_volume_free(&v);
}

/* Every lattice family reproduces linear functions (approximation order 2 or more), value and
 * gradient: on the host within float's rounding of the samples, on the device within 1e-5
 * (value) and 1e-4 (gradient). */
static void test_lattice_families_reproduce_linear_functions(void **state)
{
    (void)state;
    const double tol[4] = {1e-6, 1e-6, 1e-5, 1e-4};
    for (size_t w = 0; w < RB_COUNT(lattice_families); w++) {
        rb_filter f = tu_filter(lattice_families[w]);
        int bcc = rb_family_lattice(f.family) == RB_LATTICE_BCC;
        check_reproduces(lattice_families[w], bcc ? "ml:n=12,lattice=bcc" : "ml:n=12,lattice=fcc",
                         linear_field, tol);
    }
}

/* bcc-cubic is a quasi-interpolant of order 4 (its gain 1 + O(|w|^4), and the tricubic
 * B-spline's transform zero to fourth order at every other dual point, all of them whole
 * vectors): it reproduces every cubic polynomial from its samples, value and gradient; the
 * host within float's rounding of the samples, the device within 1e-4 and 1e-3. */
static void test_bcc_cubic_reproduces_cubic_polynomials(void **state)
{
    (void)state;
    const double tol[4] = {2e-6, 2e-5, 1e-4, 1e-3};
    check_reproduces("bcc-cubic", "ml:n=14,lattice=bcc", cubic_field, tol);
}

/* The prefiltered lattice families and the trilinear ones interpolate: in both edge modes the
 * reconstruction at every sample of the volume is the sample, on the host within 1e-6 (the
 * coefficients are floats) and on the device within 1e-5; and the coefficients are those of
 * the plain family (the same reconstruction of them, so the plain family's tests stand for the
 * prefiltered). */
static void test_interpolating_lattice_families_interpolate(void **state)
{
    (void)state;
    const char *specs[] = {"bcc-quintic:prefilter=yes", "fcc-six:prefilter=yes", "bcc-trilinear",
                           "fcc-trilinear"};
    for (size_t w = 0; w < RB_COUNT(specs); w++) {
        rb_filter f = tu_filter(specs[w]);
        rb_volume v = tu_volume(rb_family_lattice(f.family) == RB_LATTICE_BCC ? "ml:n=7,lattice=bcc"
                                                                         : "ml:n=6,lattice=fcc");
        size_t count = rb_volume_count(&v);
        double *xyz = malloc(3 * count * sizeof *xyz), *host = malloc(4 * count * sizeof *host);
        float *dev = malloc(4 * count * sizeof *dev);
        assert_non_null(xyz), assert_non_null(host), assert_non_null(dev);
        for (size_t i = 0; i < count; i++) rb_volume_point(&v, i, xyz + 3 * i);
        for (int edge = RB_EDGE_ZERO; edge <= RB_EDGE_CLAMP; edge++) {
            rb_reconstruction recon = tu_reconstruction(&v, &f, edge);
            /* prefiltered: made into coefficients */
            assert_true((recon.lattice.samples != v.samples) == rb_filter_prefiltered(&f));
            rb_probe_job job = {.recon = &recon};
            rb_probe_host(&job, xyz, count, host);
            assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, count, dev), RB_OK);
            for (size_t i = 0; i < count; i++) {
                tu_assert_close(host[4 * i], v.samples[i], 1e-6, 1, specs[w]);
                tu_assert_close(dev[4 * i], v.samples[i], 1e-5, 1, specs[w]);
            }
            rb_reconstruction_release(&recon);
        }
        free(xyz), free(host), free(dev);
        rb_volume_free(&v);
    }
}

/* A family of a lattice filter's knot planes n . u in step Z (u in units of h, from a sample),
 * where its pieces meet: its gradient jumps across them where the filter is C0. */
typedef struct {
    int normal[3];
    double step;
} knot_planes;

typedef struct {
    const char *spec;
    knot_planes planes[8]; /* ended by a step of 0 */
} plane_case;

#define AXIS_PLANES {{1, 0, 0}, 0.5}, {{0, 1, 0}, 0.5}, {{0, 0, 1}, 0.5}
/* x_i +- x_j in Z: the BCC box splines' (the linear one's pyramids and faces) */
#define BCC_PLANES {{1, 1, 0}, 1}, {{1, -1, 0}, 1}, {{1, 0, 1}, 1}, {{1, 0, -1}, 1}, \
                   {{0, 1, 1}, 1}, {{0, 1, -1}, 1}
static const plane_case plane_cases[] = {
    {"bcc-linear", {BCC_PLANES}},   {"bcc-quintic", {BCC_PLANES}}, {"bcc-trilinear", {AXIS_PLANES}},
    {"fcc-trilinear", {AXIS_PLANES}}, {"bcc-cubic", {AXIS_PLANES}},
    /* fcc-six: x_i in Z/2 and x +- y +- z in Z + 1/2 (docs/filters.md: Z/2, a superset) */
    {"fcc-six", {AXIS_PLANES, {{1, 1, 1}, 0.5}, {{1, -1, 1}, 0.5}, {{-1, 1, 1}, 0.5}, {{1, 1, -1}, 0.5}}},
};

/* The way off a knot plane of normal n to its + side (the side of the piece holding
 * p + (e, e^2, e^3), kernels/boxsplines.h): along n, turned by its first non-zero component. */
static void plus_side(const int *n, double *away)
{
    double turn = n[0] ? n[0] : n[1] ? n[1] : n[2], norm = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int a = 0; a < 3; a++) away[a] = turn * n[a] / norm;
}

/* The + side's gradient from values alone: central differences of step h 1e-8 at h 1e-6 beyond
 * p that way, inside that piece (to within about 1e-5 of its gradient at p). */
static void plus_side_gradient(const rb_reconstruction *r, const double *p, const double *away,
                               double spacing, double *grad)
{
    const double t = 1e-6 * spacing, s = 1e-8 * spacing;
    for (int a = 0; a < 3; a++) {
        double hi[3], lo[3];
        for (int b = 0; b < 3; b++) hi[b] = lo[b] = p[b] + t * away[b];
        hi[a] += s, lo[a] -= s;
        grad[a] = (rb_reconstruction_at(r, hi, NULL) - rb_reconstruction_at(r, lo, NULL)) / (2 * s);
    }
}

/* On a knot plane the gradient is one side's, the + side's (never a mixture of the two sides,
 * the derivative of neither): at 20 points exactly on each plane family of each lattice filter
 * (coordinates of 12 bits below the spacing, exact in float), and 1e-7 h and 1e-5 h beside them
 * on the + side (in float the first round onto the plane: u's ulp is 2.4e-7 to 4.8e-7 h there),
 * host and device against the + side's gradient from the values; and a linear field's
 * gradient, which every piece reproduces, exactly on the planes. */
static void test_knot_plane_gradient_is_one_sides(void **state)
{
    (void)state;
    enum { COUNT = 20 };
    for (size_t w = 0; w < RB_COUNT(plane_cases); w++) {
        const plane_case *c = &plane_cases[w];
        rb_filter f = tu_filter(c->spec);
        int bcc = rb_family_lattice(f.family) == RB_LATTICE_BCC;
        rb_volume v = tu_volume(bcc ? "ml:n=8,lattice=bcc" : "ml:n=8,lattice=fcc");
        rb_volume flat = tu_volume(bcc ? "ml:n=8,lattice=bcc" : "ml:n=8,lattice=fcc");
        for (size_t i = 0; i < rb_volume_count(&flat); i++) {
            double x[3], g[3];
            rb_volume_point(&flat, i, x);
            flat.samples[i] = (float)linear_field(x, g);
        }
        rb_reconstruction recon = tu_reconstruction(&v, &f, RB_EDGE_ZERO);
        rb_reconstruction linear = tu_reconstruction(&flat, &f, RB_EDGE_ZERO);
        rb_probe_job job = {.recon = &recon}, flat_job = {.recon = &linear};
        rb_rng rng = {41};
        for (const knot_planes *k = c->planes; k->step > 0; k++) {
            double xyz[3 * 3 * COUNT], host[4 * 3 * COUNT], flat_host[4 * COUNT];
            float dev[4 * 3 * COUNT], flat_dev[4 * COUNT];
            int last = k->normal[2] ? 2 : k->normal[1] ? 1 : 0; /* the axis put on a plane */
            double away[3];
            plus_side(k->normal, away);
            for (int i = 0; i < COUNT; i++) {
                double u[3], along = 0;
                for (int a = 0; a < 3; a++) u[a] = ldexp(floor(ldexp(rb_rng_uniform(&rng, 2.5, 4.5), 12)), -12);
                for (int a = 0; a < 3; a++) along += a == last ? 0 : k->normal[a] * u[a];
                double plane = k->step * floor((along + k->normal[last] * u[last]) / k->step + 0.5);
                u[last] = (plane - along) * k->normal[last]; /* the normal's components are +-1 or 0 */
                for (int a = 0; a < 3; a++) {
                    xyz[3 * i + a] = v.origin[a] + u[a] * v.spacing[a];
                    xyz[3 * (COUNT + i) + a] = xyz[3 * i + a] + 1e-7 * v.spacing[a] * away[a];
                    xyz[3 * (2 * COUNT + i) + a] = xyz[3 * i + a] + 1e-5 * v.spacing[a] * away[a];
                }
            }
            rb_probe_host(&job, xyz, 3 * COUNT, host);
            rb_probe_host(&flat_job, xyz, COUNT, flat_host);
            assert_int_equal(rb_probe_device(&tu_cl, &job, xyz, 3 * COUNT, dev), RB_OK);
            assert_int_equal(rb_probe_device(&tu_cl, &flat_job, xyz, COUNT, flat_dev), RB_OK);
            for (int i = 0; i < 3 * COUNT; i++) {
                double want[3], gscale = 1, g[3];
                plus_side_gradient(&recon, xyz + 3 * (i % COUNT), away, v.spacing[0], want);
                for (int a = 0; a < 3; a++) gscale = fmax(gscale, fabs(want[a]));
                for (int a = 0; a < 3; a++) {
                    tu_assert_close(host[4 * i + 1 + a], want[a], 1e-4, gscale, c->spec);
                    tu_assert_close(dev[4 * i + 1 + a], want[a], 1e-4, gscale, c->spec);
                }
                if (i >= COUNT) continue;
                linear_field(xyz + 3 * i, g);
                for (int a = 0; a < 3; a++) {
                    tu_assert_close(flat_host[4 * i + 1 + a], g[a], 1e-6, 1, c->spec);
                    tu_assert_close(flat_dev[4 * i + 1 + a], g[a], 1e-4, 1, c->spec);
                }
            }
        }
        rb_reconstruction_release(&recon);
        rb_reconstruction_release(&linear);
        rb_volume_free(&v);
        rb_volume_free(&flat);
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
        cmocka_unit_test(test_family_weights_are_the_recurrence),
        cmocka_unit_test(test_lattice_probe_is_the_brute_force_sum),
        cmocka_unit_test(test_lattice_families_reproduce_linear_functions),
        cmocka_unit_test(test_bcc_cubic_reproduces_cubic_polynomials),
        cmocka_unit_test(test_interpolating_lattice_families_interpolate),
        cmocka_unit_test(test_knot_plane_gradient_is_one_sides),
    };
    return cmocka_run_group_tests(tests, tu_setup_device, tu_teardown_device);
}
