/* The filter catalogue (SPEC §3): properties checked over every family and alias, so a new
 * filter is tested the moment it is added. Expected values come from the definitions. */
#include "testutil.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "rng.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const extra_specs[] = {
    "cubic:B=0,C=1",       "cubic:B=0.5,C=0.85",       "cubic:B=0.26,C=0.1",
    "gauss:sigma=0.6,r=2", "gauss:sigma=0.75,r=2.5",   "cosbell:r=1",
    "cosbell:r=2",         "wsinc:r=4.78",             "wsinc:r=2.3",
    "wsinc:r=6",           "rcosbell:r=2",             "w3sinc:r=6",
    "w3sinc:r=4,form=printed", "w3sinc:r=3",
    "bspline:n=0", "bspline:n=1", "bspline:n=2", "bspline:n=4", "bspline:n=5", "bspline:n=6",
    "bspline:n=7", "bspline:n=2,prefilter=yes", "bspline:n=4,prefilter=yes",
    "bspline:n=5,prefilter=yes", "bspline:n=6,prefilter=yes", "bspline:n=7,prefilter=yes",
    "omoms:n=5", "spline:n=16", "spline:n=64", "sinc:r=4,window=kaiser,alpha=5",
    "sinc:r=4,window=hann", "sinc:r=4,window=hamming", "sinc:r=4,window=blackman",
    "sinc:r=5,window=blackman-harris", "sinc:r=4,window=nuttall",
    "sinc:r=4,window=blackman-nuttall", "sinc:r=3,window=welch", "sinc:r=3,window=cosine",
    "sinc:r=2,window=box", "sinc:r=3,norm=sum", "sinc:r=4,window=hann,norm=sum",
    "sinc:r=2.5,window=kaiser,norm=sum",
};

/* Every family at its defaults, every alias, and the extra specs above. */
static int families_and_aliases(rb_filter *out, int cap, int with_lattice_families)
{
    int n = 0, na;
    for (int i = 0; i < rb_family_count() && n < cap; i++) {
        if (rb_family(i)->symmetry == RB_BOX && !with_lattice_families) continue;
        out[n++] = rb_family_default(i);
    }
    const rb_alias_info *aliases = rb_aliases(&na);
    for (int i = 0; i < na && n < cap; i++) out[n++] = rb_alias_filter(&aliases[i]);
    for (size_t i = 0; i < RB_COUNT(extra_specs) && n < cap; i++)
        assert_int_equal(rb_filter_parse(extra_specs[i], &out[n++]), RB_OK);
    return n;
}

/* Every filter with a profile: the catalogue's but the lattice families (a 3D weight each,
 * tests/test_boxsplines.c); and every filter. */
static int catalogue(rb_filter *out, int cap) { return families_and_aliases(out, cap, 0); }
static int every_filter(rb_filter *out, int cap) { return families_and_aliases(out, cap, 1); }

static double weight_at(double x, const void *f)
{
    double dw;
    return rb_filter_weight(f, x, &dw);
}

static double radial_mass(double r, const void *f) { return 4 * TU_PI * r * r * weight_at(r, f); }

static void describe(const rb_filter *f, char *buf, size_t size) { rb_filter_format(f, buf, size); }

static void test_every_family_has_host_entry(void **state)
{
    (void)state;
    for (int i = 0; i < rb_family_count(); i++) {
        assert_non_null(rb_family(i)->title);
        assert_non_null(rb_family(i)->section);
        assert_non_null(rb_family_name(i));
    }
}

/* The choices a parameter with a role must have, in this order (the catalogue reads their
 * indices): none for the radius, a number. */
static const char *const *role_choices(int role)
{
    static const char *const norm[] = {"integral", "sum", NULL};
    static const char *const weights[] = {"exact", "8bit", "texture", NULL};
    static const char *const prefilter[] = {"no", "yes", NULL};
    static const char *const *const of[] = {NULL, NULL, norm, weights, prefilter};
    return of[role];
}

/* The table's entries are whole: each role at most once, with its choices; one source of the
 * radius (support(), the radius parameter, or a fixed radius); one of the tap's operation
 * counts (fixed, or operations() from the parameters); a prefilter parameter with the poles of
 * its sampled kernel (a CC family's), and a prefiltered filter's kernel filter the same family
 * unprefiltered, with up to RB_MAX_POLES poles inside the unit circle (stable recursions both
 * ways). */
static void test_every_family_entry_is_whole(void **state)
{
    (void)state;
    for (int i = 0; i < rb_family_count(); i++) {
        const rb_family_info *info = rb_family(i);
        for (int role = RB_ROLE_RADIUS; role <= RB_ROLE_PREFILTER; role++) {
            int k = rb_family_role(i, role), seen = 0;
            for (int j = 0; j < info->nparams; j++) seen += info->params[j].role == role;
            assert_true(seen <= 1);
            if (k < 0) continue;
            const char *const *want = role_choices(role), *const *have = info->params[k].choices;
            assert_true(!want == !have);
            for (int c = 0; want && (want[c] || have[c]); c++) {
                assert_non_null(want[c]);
                assert_non_null(have[c]);
                assert_string_equal(want[c], have[c]);
            }
        }
        int by_param = rb_family_role(i, RB_ROLE_RADIUS) >= 0;
        assert_int_equal(!!info->support + by_param + (info->radius > 0), 1);
        int fixed_ops = info->tap_operations[0] > 0 && info->tap_operations[1] >= info->tap_operations[0];
        int no_ops = info->tap_operations[0] == 0 && info->tap_operations[1] == 0;
        assert_true(info->operations ? no_ops : fixed_ops);
        int prefilter = rb_family_role(i, RB_ROLE_PREFILTER) >= 0;
        assert_true(prefilter == !!info->poles || info->symmetry == RB_BOX);
    }
    rb_filter f[128];
    int n = every_filter(f, 128);
    for (int i = 0; i < n; i++) {
        double poles[RB_MAX_POLES], none[RB_MAX_POLES];
        rb_filter kernel;
        int npoles = rb_filter_poles(&f[i], poles);
        assert_int_equal(rb_filter_kernel(&f[i], &kernel), RB_OK);
        assert_int_equal(kernel.family, f[i].family);
        assert_int_equal(rb_filter_poles(&kernel, none), 0);
        assert_true(npoles >= 0 && npoles <= RB_MAX_POLES);
        for (int k = 0; k < npoles; k++) assert_true(fabs(poles[k]) < 1);
    }
}

/* Unit integral over R^3 (paper §4): per axis for separable filters, 4 pi int r^2 h_r for
 * spherical ones; by the test's own adaptive Simpson on half-sample pieces (or the
 * profile's own finer panels) over the support [c - r, c + r]. */
static void test_unit_integral_every_filter(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = catalogue(f, 128);
    for (int i = 0; i < n; i++) {
        char name[128];
        describe(&f[i], name, sizeof name);
        double integral = rb_family_symmetry(f[i].family) == RB_SPHERICAL
                              ? tu_integrate(radial_mass, &f[i], 0, f[i].radius, 0.5)
                              : tu_integrate(weight_at, &f[i], f[i].center - f[i].radius,
                                             f[i].center + f[i].radius,
                                             fmin(0.5, rb_filter_breaks(&f[i]).period));
        tu_assert_close(integral, 1, 1e-9, 1, name);
    }
}

/* Zero at the upper end of the support and beyond either end (a separable profile's support
 * is [c - r, c + r], a radial one's [0, r]). */
static void test_zero_at_and_beyond_radius(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = catalogue(f, 128);
    for (int i = 0; i < n; i++) {
        const double beyond[] = {0, 1e-9, 0.3, 7};
        double c = f[i].center, r = f[i].radius;
        for (size_t k = 0; k < RB_COUNT(beyond); k++) {
            double dw, w = rb_filter_weight(&f[i], c + r + beyond[k], &dw);
            assert_true(w == 0 && dw == 0);
            if (!beyond[k] || rb_family_symmetry(f[i].family) == RB_SPHERICAL) continue;
            w = rb_filter_weight(&f[i], c - r - beyond[k], &dw);
            assert_true(w == 0 && dw == 0);
        }
    }
}

/* Away from the break points (the filter's declared breaks) the derivative is the
 * slope: central difference with step 1e-5 has error ~ h^2 |w'''| / 6 < 1e-8 for these
 * profiles. */
static void test_derivative_matches_central_difference(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = catalogue(f, 128);
    rb_rng rng = {7};
    for (int i = 0; i < n; i++) {
        char name[128];
        describe(&f[i], name, sizeof name);
        double dw0, scale = fabs(rb_filter_weight(&f[i], 0, &dw0)) / f[i].radius;
        double c = f[i].center, r = f[i].radius;
        rb_breaks breaks = rb_filter_breaks(&f[i]);
        for (int t = 0; t < 2000; t++) {
            double x = rb_rng_uniform(&rng, c - r, c + r), dw, d1, d2, h = 1e-5;
            if (rb_breaks_distance(&breaks, x) < 1e-3 * breaks.period || r - fabs(x - c) < 1e-3)
                continue;
            rb_filter_weight(&f[i], x, &dw);
            double cd = (rb_filter_weight(&f[i], x + h, &d1) - rb_filter_weight(&f[i], x - h, &d2)) / (2 * h);
            tu_assert_close(dw, cd, 1e-6, scale, name);
        }
    }
}

/* The kernels' tap polynomials (rb_filter_tap_table) are the profile: at fractions between
 * the knots every tap's polynomial and its derivative equal the profile at that tap's distance
 * (exactly for the piecewise polynomials, within the fit's tolerance for the smooth ones), the
 * last tap weighs 0 where it lies beyond the support, and the taps past ceil(2r) weigh 0. At
 * least the tent, the BC cubics, the B-splines, o-MOMS, the Panorama splines, the windowed
 * sincs, the Gaussian and the cosine bell have them. */
static void test_tap_polynomials_are_the_profile(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = catalogue(f, 128), with = 0;
    for (int i = 0; i < n; i++) {
        rb_filter k;
        assert_int_equal(rb_filter_kernel(&f[i], &k), RB_OK);
        int terms = rb_filter_tap_terms(&k), taps = (int)rb_filter_axis_taps(&k);
        if (!terms) continue;
        with++;
        char name[128];
        describe(&k, name, sizeof name);
        double a[RB_TAP_STRIDE * RB_TAP_STRIDE];
        rb_filter_tap_table(&k, a);
        /* exact: to double's rounding; a fit: within its tolerance of the largest weight (slope) */
        int exact = rb_filter_tap_exact(&k);
        double tol = exact ? 1e-13 : 2 * RB_TAP_FIT_TOLERANCE, dtol = exact ? 1e-11 : tol;
        double peak = 0, dpeak = 0;
        for (int j = 0; j < 1000; j++) {
            for (int t = 0; t < taps; t++) {
                double dh, h = k.norm * rb_profile(&k, (j + 0.5) / 1000 + k.center + k.radius - 1 - t, &dh);
                peak = fmax(peak, fabs(h)), dpeak = fmax(dpeak, fabs(k.norm * dh));
            }
        }
        for (int j = 0; j < 1000; j++) {
            double phi = (j + 0.5) / 1000, psi = phi - 0.5;
            for (int t = 0; t < RB_TAP_STRIDE; t++) {
                double w = 0, d = 0, dh, x = phi + k.center + k.radius - 1 - t;
                for (int c = terms - 1; c >= 0; c--) {
                    d = d * psi + w;
                    w = w * psi + a[c * RB_TAP_STRIDE + t];
                }
                if (t == taps - 1 && phi < a[terms * RB_TAP_STRIDE]) w = d = 0; /* beyond */
                /* the unnormalised weights (a filter normalised by sum: the kernels divide) */
                double h = t < taps ? k.norm * rb_profile(&k, x, &dh) : (dh = 0);
                tu_assert_close(w, h, tol, peak, name);
                tu_assert_close(d, k.norm * dh, dtol, dpeak, name);
            }
        }
    }
    assert_true(with >= 40);
    const char *have[] = {"tent", "cubic", "bspline:n=0", "bspline:n=7", "omoms:n=5",
                          "spline:n=64", "wsinc", "wsinc:r=4.78", "gauss", "cosbell",
                          "sinc:r=4,window=kaiser,alpha=20", "sinc:r=3,norm=sum"};
    for (size_t i = 0; i < RB_COUNT(have); i++) {
        rb_filter g, kernel;
        assert_int_equal(rb_filter_parse(have[i], &g), RB_OK);
        assert_int_equal(rb_filter_kernel(&g, &kernel), RB_OK);
        if (!rb_filter_tap_terms(&kernel)) fail_msg("%s has no tap polynomials", have[i]);
    }
}

static void assert_same_filter(const rb_filter *a, const rb_filter *b, const char *name)
{
    if (a->family != b->family || a->radius != b->radius || a->norm != b->norm ||
        memcmp(a->p, b->p, sizeof a->p) != 0)
        fail_msg("round trip changed %s", name);
}

static void test_spec_round_trip_every_entry(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = every_filter(f, 128);
    for (int i = 0; i < n; i++) {
        char first[256], second[256];
        rb_filter again;
        describe(&f[i], first, sizeof first);
        assert_int_equal(rb_filter_parse(first, &again), RB_OK);
        assert_same_filter(&f[i], &again, first);
        describe(&again, second, sizeof second);
        assert_string_equal(first, second);
    }
}

static void test_aliases_name_the_paper_filters(void **state)
{
    (void)state;
    rb_filter f;
    char buf[128];
    assert_int_equal(rb_filter_parse("bspline", &f), RB_OK);
    rb_filter_format(&f, buf, sizeof buf);
    assert_string_equal(buf, "bspline:n=3");
    assert_int_equal(rb_filter_parse("cubic-prefiltered", &f), RB_OK);
    rb_filter_format(&f, buf, sizeof buf);
    assert_string_equal(buf, "bspline:n=3,prefilter=yes");
    assert_int_equal(rb_filter_parse("lanczos3", &f), RB_OK);
    rb_filter_format(&f, buf, sizeof buf);
    assert_string_equal(buf, "sinc:r=3");
    assert_int_equal(rb_filter_parse("catmull-rom", &f), RB_OK);
    rb_filter_format(&f, buf, sizeof buf);
    assert_string_equal(buf, "cubic:B=0,C=0.5");
    assert_int_equal(rb_filter_parse("mitchell", &f), RB_OK);
    assert_true(f.p[0] == 1.0 / 3 && f.p[1] == 1.0 / 3);
    assert_int_equal(rb_filter_parse("trilinear", &f), RB_OK);
    assert_int_equal(f.family, rb_family_find("tent"));
    int na;
    const rb_alias_info *aliases = rb_aliases(&na);
    for (int i = 0; i < na; i++) { /* each alias's spec parses, and is canonical */
        assert_int_equal(rb_filter_parse(aliases[i].spec, &f), RB_OK);
        rb_filter_format(&f, buf, sizeof buf);
        assert_string_equal(buf, aliases[i].spec);
        assert_true(rb_alias_filter(&aliases[i]).family == f.family);
    }
}

/* Every filter and the kernel filter it convolves count the operations of a tap: at least one
 * for the weight, and no fewer with its derivative (a family whose count was left out would
 * give 0 here, and the probe's physical bound with it). */
static void test_every_filter_counts_its_operations(void **state)
{
    (void)state;
    rb_filter f[128];
    int n = every_filter(f, 128);
    for (int i = 0; i < n; i++) {
        rb_filter kernel;
        double ops[2], kops[2];
        char name[256];
        describe(&f[i], name, sizeof name);
        assert_int_equal(rb_filter_kernel(&f[i], &kernel), RB_OK);
        rb_filter_tap_operations(&f[i], ops);
        rb_filter_tap_operations(&kernel, kops);
        if (!(ops[0] >= 1 && ops[1] >= ops[0] && kops[0] >= 1 && kops[1] >= kops[0]))
            fail_msg("%s: operations {%g, %g}, its kernel's {%g, %g}", name, ops[0], ops[1],
                     kops[0], kops[1]);
    }
}

/* A filter keeps the name it was given by as its label, a copy that outlives the text (a sweep
 * formats its specs into one buffer); made, not parsed, it has none: the canonical spec. */
static void test_label_is_the_name_given(void **state)
{
    (void)state;
    char text[64] = "mitchell", buf[256];
    rb_filter f, g, long_named;
    assert_int_equal(rb_filter_parse(text, &f), RB_OK);
    strcpy(text, "cubic:B=.5,C=.85");
    assert_int_equal(rb_filter_parse(text, &g), RB_OK);
    memset(text, 'x', sizeof text - 1);
    assert_string_equal(rb_filter_label(&f, buf, sizeof buf), "mitchell");
    assert_string_equal(rb_filter_label(&g, buf, sizeof buf), "cubic:B=.5,C=.85");
    double p[RB_MAX_PARAMS] = {0.5, 0.85};
    rb_filter made = rb_filter_make(rb_family_find("cubic"), p);
    assert_string_equal(rb_filter_label(&made, buf, sizeof buf), "cubic:B=0.5,C=0.85");
    int na;
    const rb_alias_info *aliases = rb_aliases(&na);
    for (int i = 0; i < na; i++) {
        rb_filter a = rb_alias_filter(&aliases[i]);
        assert_string_equal(rb_filter_label(&a, buf, sizeof buf), aliases[i].name);
    }
    char digits[RB_LABEL_MAX + 16] = "cubic:C=0,B=0.";
    size_t used = strlen(digits); /* a name longer than a label holds: the canonical spec */
    memset(digits + used, '5', sizeof digits - used - 1);
    digits[sizeof digits - 1] = '\0';
    assert_int_equal(rb_filter_parse(digits, &long_named), RB_OK);
    assert_string_equal(rb_filter_label(&long_named, buf, sizeof buf), "cubic:B=0.5555555555555556,C=0");
}

/* Tent and every BC cubic sum to one over the integer shifts (Mitchell–Netravali: the family
 * is normalised so for all B, C). */
static void test_tent_and_cubics_partition_of_unity(void **state)
{
    (void)state;
    rb_rng rng = {3};
    for (int b = 0; b <= 10; b++) {
        for (int c = -1; c <= 10; c++) {
            double p[2] = {b / 10.0, c / 10.0};
            rb_filter f = c < 0 ? rb_filter_make(rb_family_find("tent"), p) : rb_filter_make(rb_family_find("cubic"), p);
            for (int t = 0; t < 50; t++) {
                double x = rb_rng_uniform(&rng, -3, 3), sum = 0, dw;
                for (int k = -6; k <= 6; k++) sum += rb_filter_weight(&f, x - k, &dw);
                tu_assert_close(sum, 1, 1e-14, 1, "partition of unity");
            }
        }
    }
}

/* B-spline: 2/3 at 0, 1/6 at 1; Catmull-Rom interpolates: 1 at 0, 0 at the other integers. */
static void test_cubic_values_at_integers(void **state)
{
    (void)state;
    rb_filter bs, cr;
    double dw;
    assert_int_equal(rb_filter_parse("bspline", &bs), RB_OK);
    assert_int_equal(rb_filter_parse("catmull-rom", &cr), RB_OK);
    tu_assert_close(rb_filter_weight(&bs, 0, &dw), 2.0 / 3, 1e-15, 1, "bspline(0)");
    tu_assert_close(rb_filter_weight(&bs, 1, &dw), 1.0 / 6, 1e-15, 1, "bspline(1)");
    tu_assert_close(rb_filter_weight(&cr, 0, &dw), 1, 1e-15, 1, "catmull-rom(0)");
    tu_assert_close(rb_filter_weight(&cr, 1, &dw), 0, 1e-15, 1, "catmull-rom(1)");
    tu_assert_close(rb_filter_weight(&cr, -1, &dw), 0, 1e-15, 1, "catmull-rom(-1)");
}

/* wsinc as printed, written out here: (1 + cos(pi x/4)) sin(pi x)/(pi x). */
static double wsinc4_profile(double x, const void *ctx)
{
    (void)ctx;
    double s = x == 0 ? 1 : sin(TU_PI * x) / (TU_PI * x);
    return (1 + cos(TU_PI * x / 4)) * s;
}

/* At x_m = 4 the windowed sinc's zeros are the nonzero integers, and h(0) is 2 / I with
 * I = int (1 + cos(pi x/4)) sinc(x) dx (not exactly 1: the window changes the integral). */
static void test_wsinc4_zero_at_integers_and_centre_value(void **state)
{
    (void)state;
    rb_filter f;
    double dw;
    assert_int_equal(rb_filter_parse("wsinc:r=4", &f), RB_OK);
    for (int k = 1; k <= 4; k++) {
        tu_assert_close(rb_filter_weight(&f, k, &dw), 0, 1e-15, 1, "wsinc r=4 at k");
        tu_assert_close(rb_filter_weight(&f, -k, &dw), 0, 1e-15, 1, "wsinc r=4 at -k");
    }
    double integral = 2 * tu_integrate(wsinc4_profile, NULL, 0, 4, 0.5);
    tu_assert_close(rb_filter_weight(&f, 0, &dw), 2 / integral, 1e-12, 1, "wsinc r=4 at 0");
    assert_true(fabs(2 / integral - 1) > 1e-4);
}

/* The printed 3-sinc form: (1 + cos(pi a)) (sin a - a cos a) / a^3, a = r/r_m (limit 1/3
 * at 0), written out here; the catalogue's must be proportional to it. */
static void test_w3sinc_printed_form_follows_paper(void **state)
{
    (void)state;
    rb_filter f;
    double dw;
    assert_int_equal(rb_filter_parse("w3sinc:r=4,form=printed", &f), RB_OK);
    double h0 = rb_filter_weight(&f, 0, &dw);
    for (double r = 0.25; r < 4; r += 0.25) {
        double a = r / 4, printed = (1 + cos(TU_PI * a)) * (sin(a) - a * cos(a)) / (a * a * a);
        tu_assert_close(rb_filter_weight(&f, r, &dw) / h0, printed / (2.0 / 3), 1e-12, 1,
                        "printed w3sinc");
    }
}

/* The spherical w3sinc (SPEC §3.1): zero where the 3-sinc is, tan t = t, t = 4 pi r/r_m;
 * the first root is t = 4.493409457909064. */
static void test_w3sinc_zero_at_sinc3_root(void **state)
{
    (void)state;
    rb_filter f;
    double dw;
    assert_int_equal(rb_filter_parse("w3sinc:r=4", &f), RB_OK);
    double r = 4.493409457909064 * 4 / (4 * TU_PI);
    tu_assert_close(rb_filter_weight(&f, r, &dw), 0, 1e-13, rb_filter_weight(&f, 0, &dw), "root");
}

static int device_eval(rb_cl *cl, const rb_filter *f, const float *x, int n, float *out)
{
    int st = RB_OK;
    cl_program program = NULL;
    cl_kernel k = NULL;
    cl_mem words = NULL, xs = NULL, res = NULL;
    char options[256];
    rb_filter_build_options(f, 0, options, sizeof options);
    if ((st = rb_cl_build(cl, "filters.cl", options, &program)) ||
        (st = rb_cl_kernel(program, "filter_eval", &k)) ||
        (st = rb_cl_filter_buffer(cl, f, 0, &words)) ||
        (st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, n * sizeof(float), x, &xs)) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, 2 * n * sizeof(float), NULL, &res)) ||
        (st = rb_cl_args(k, RB_ARG(words), RB_ARG(xs), RB_ARG(res), RB_ARG(n))))
        goto cleanup;
    size_t global = (size_t)n;
    RB_CL_CHECK(clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, NULL, 0, NULL, NULL));
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, res, CL_TRUE, 0, 2 * n * sizeof(float), out, 0,
                                    NULL, NULL));
cleanup:
    if (res) clReleaseMemObject(res);
    if (xs) clReleaseMemObject(xs);
    if (words) clReleaseMemObject(words);
    if (k) clReleaseKernel(k);
    if (program) clReleaseProgram(program);
    return st;
}

/* The device (float) evaluates the same formulas as the host (double): within 1e-5 of the
 * profile's scale (its largest value, or slope) at 10^4 random points. */
static void test_device_matches_host_every_filter(void **state)
{
    (void)state;
    rb_cl cl;
    tu_open_device(&cl);
    rb_filter f[128];
    int n = catalogue(f, 128), count = 10000;
    float *x = malloc(count * sizeof(float)), *out = malloc(2 * count * sizeof(float));
    assert_non_null(x);
    assert_non_null(out);
    rb_rng rng = {11};
    for (int i = 0; i < n; i++) {
        char name[128];
        describe(&f[i], name, sizeof name);
        int spherical = rb_family_symmetry(f[i].family) == RB_SPHERICAL;
        for (int t = 0; t < count; t++)
            x[t] = (float)rb_rng_uniform(&rng, spherical ? 0 : -f[i].radius - 0.5, f[i].radius + 0.5);
        assert_int_equal(device_eval(&cl, &f[i], x, count, out), RB_OK);
        double wmax = 0, dmax = 0, w[2];
        for (int t = 0; t < count; t++) {
            w[0] = rb_filter_weight(&f[i], x[t], &w[1]);
            wmax = fmax(wmax, fabs(w[0]));
            dmax = fmax(dmax, fabs(w[1]));
        }
        for (int t = 0; t < count; t++) {
            w[0] = rb_filter_weight(&f[i], x[t], &w[1]);
            tu_assert_close(out[2 * t], w[0], 1e-5, wmax, name);
            tu_assert_close(out[2 * t + 1], w[1], 1e-5, dmax, name);
        }
    }
    free(x);
    free(out);
    rb_cl_close(&cl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_family_has_host_entry),
        cmocka_unit_test(test_every_family_entry_is_whole),
        cmocka_unit_test(test_unit_integral_every_filter),
        cmocka_unit_test(test_zero_at_and_beyond_radius),
        cmocka_unit_test(test_derivative_matches_central_difference),
        cmocka_unit_test(test_tap_polynomials_are_the_profile),
        cmocka_unit_test(test_spec_round_trip_every_entry),
        cmocka_unit_test(test_aliases_name_the_paper_filters),
        cmocka_unit_test(test_every_filter_counts_its_operations),
        cmocka_unit_test(test_label_is_the_name_given),
        cmocka_unit_test(test_tent_and_cubics_partition_of_unity),
        cmocka_unit_test(test_cubic_values_at_integers),
        cmocka_unit_test(test_wsinc4_zero_at_integers_and_centre_value),
        cmocka_unit_test(test_w3sinc_printed_form_follows_paper),
        cmocka_unit_test(test_w3sinc_zero_at_sinc3_root),
        cmocka_unit_test(test_device_matches_host_every_filter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
