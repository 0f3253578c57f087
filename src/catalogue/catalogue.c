#include "catalogue/catalogue.h"

#include "common.h"
#include "catalogue/boxspline.h"
#include "catalogue/passband.h"
#include "catalogue/pieces.h"
#include "catalogue/quad.h"
#include "catalogue/spec.h"
#include "catalogue/windows.h"
#include "io/csv.h"
#include "io/number.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Below half a sample a support leaves most points farther than r from every sample, where
 * the reconstruction is 0 whatever the samples (the metrics stay exact, P growing as r^-3). */
#define RADIUS(def)                                                                           \
    {"r", def, 0.5, RB_MAX_RADIUS, NULL, NULL, NULL,                                         \
     "below 0.5 a point can be farther than r from every sample, where the reconstruction is 0", \
     RB_ROLE_RADIUS}

static const char *const w3sinc_forms[] = {"sinc", "printed", NULL};
static const char *const no_yes[] = {"no", "yes", NULL};
static const char *const norms[] = {"integral", "sum", NULL};
/* The weights as the formulas give them; as the GPU's texture unit forms them from linear
 * fetches whose fractions it holds in 9-bit fixed point with 8 fractional bits (CUDA
 * programming guide, "Linear filtering"), emulated: rb_fetch_pair in kernels/axis.h;
 * or by the device's own texture unit, the samples an image3d_t read with linear filtering
 * (rb_reconstruct_texture; the host reference takes the exact weights). */
static const char *const weight_modes[] = {"exact", "8bit", "texture", NULL};
enum { WEIGHTS_EXACT, WEIGHTS_8BIT, WEIGHTS_TEXTURE };
#define WEIGHTS {"weights", 0, 0, 0, NULL, weight_modes, NULL, NULL, RB_ROLE_WEIGHTS}
#define NORM {"norm", 0, 0, 0, NULL, norms, NULL, NULL, RB_ROLE_NORM}
#define PREFILTER(def) {"prefilter", def, 0, 0, NULL, no_yes, NULL, NULL, RB_ROLE_PREFILTER}

/* Closed-form normalisations: 1 / (integral of the profile over R, or over R^3 for a
 * spherical profile). */
static double norm_one(const double *p) { (void)p; return 1; }
static double norm_gauss(const double *p)
{
    return 1 / (p[0] * sqrt(2 * RB_PI) * erf(p[1] / (p[0] * sqrt(2))));
}
static double norm_cosbell(const double *p) { return 1 / (2 * p[0]); }
/* 4 pi int_0^R r^2 (1 + cos(pi r/R)) dr = 4 pi R^3 (1/3 - 2/pi^2) */
static double norm_rcosbell(const double *p)
{
    return 1 / (4 * RB_PI * p[0] * p[0] * p[0] * (1.0 / 3 - 2 / (RB_PI * RB_PI)));
}

/* Pass-band designs (§4.3): N odd, 3..15; 0 < f_m < 1/2; J whole, 64..512. Support
 * [-M, M + 1) = 1/2 +- N/2; the profile is linear between offsets j/J. */
static int check_passband(const double *p, const char *spec)
{
    if (p[0] != floor(p[0]) || (int)p[0] % 2 == 0 || p[0] < 3 || p[0] > RB_PASSBAND_MAX_TAPS) {
        rb_error("n=%g in '%s' must be an odd number of taps from 3 to 15", p[0], spec);
        return RB_ERR_INPUT;
    }
    if (p[1] >= 0.5) {
        rb_error("fm=%g in '%s' must be below 0.5 cycles per sample (0 < fm < 0.5)", p[1], spec);
        return RB_ERR_INPUT;
    }
    if (p[2] != floor(p[2]) || p[2] < 64) {
        rb_error("offsets=%g in '%s' must be a whole number from 64 to 512", p[2], spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static void support_passband(const rb_filter *f, double *radius, double *center)
{
    *radius = f->p[0] / 2, *center = 0.5;
}

/* Linear between the offsets j / J. */
static void breaks_passband(const rb_filter *f, rb_breaks *b) { *b = rb_breaks_every(1 / f->p[2]); }

/* The design's taps and slopes, made once per run. */
static size_t table_passband(const double *p, const double **values)
{
    const rb_passband *design = rb_passband_design((int)p[0], p[1], (int)p[2]);
    *values = design ? design->w : NULL;
    return RB_PASSBAND_TABLE((int)p[0], (int)p[2]);
}

/* The Gaussian resolved: on a panel of a sample 16 Gauss–Legendre points follow a Gaussian of
 * sigma 0.15 to 1e-12 but leave S 2.7e-9 off at 0.1, so panels of at most 5 sigma. */
static void breaks_gauss(const rb_filter *f, rb_breaks *b) { *b = rb_breaks_finer(*b, 5 * f->p[0]); }

/* B-splines (SPEC §15): degree n whole, 0..7. */
static int check_bspline(const double *p, const char *spec)
{
    if (p[0] != floor(p[0]) || p[0] < 0) {
        rb_error("n=%g in '%s' must be a whole degree from 0 to %d", p[0], spec,
                 RB_SPLINE_MAX_DEGREE);
        return RB_ERR_INPUT;
    }
    if (p[2] != WEIGHTS_EXACT && p[0] != 3) {
        rb_error("weights=%s in '%s' needs n=3 (the 8-fetch scheme is the cubic's)",
                 weight_modes[(int)p[2]], spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static int check_omoms(const double *p, const char *spec)
{
    if (p[0] != 3 && p[0] != 5) {
        rb_error("n=%g in '%s' must be 3 or 5 (the o-MOMS degrees)", p[0], spec);
        return RB_ERR_INPUT;
    }
    if (p[1] == 0) {
        rb_error("prefilter=no in '%s': o-MOMS is defined interpolating (prefilter=yes only)", spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static int check_panorama(const double *p, const char *spec)
{
    if (p[0] != 16 && p[0] != 36 && p[0] != 64) {
        rb_error("n=%g in '%s' must be 16, 36 or 64 (spline16, spline36, spline64)", p[0], spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* Windowed sincs: normalised by sum, every position needs a tap within the radius. */
static int check_sinc(const double *p, const char *spec)
{
    if (p[3] == 1 && p[0] <= 0.5) {
        rb_error("r=%g in '%s': norm=sum needs r > 0.5 (nearer, some positions have no tap "
                 "to divide by)", p[0], spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* Operations of rb_profile_pieces for T terms on P pieces: |x|, offset, floor, clamp, fraction;
 * a selection over the pieces for each coefficient of a row; Horner; the support's select.
 * With the derivative, Horner's second line and its sign. */
static void operations_pieces(const rb_filter *f, double ops[2])
{
    double pieces = f->table[1], terms = f->table[2];
    ops[0] = 5 + (pieces - 1) * terms + (terms - 1) + 2;
    ops[1] = ops[0] + (terms - 1) + 2;
}

/* The tap polynomials' terms: the tent's lines, the BC cubics, the pieces' degree + 1. Every
 * piece of these spans the whole numbers (the even B-splines: the halves, but their middle
 * piece is one polynomial across 0), so each tap's weight is one polynomial of the fraction,
 * exactly. The smooth profiles (RB_TAP_FIT) are fitted instead (plan_taps). */
static int tap_terms_linear(const rb_filter *f) { return (void)f, 2; }
static int tap_terms_cubic(const rb_filter *f) { return (void)f, 4; }
static int tap_terms_pieces(const rb_filter *f) { return (int)f->table[2]; }
static int tap_terms_fit(const rb_filter *f) { return (void)f, RB_TAP_FIT; }

/* sinc (its sine and cosine, series selects) times the window, by sum: the tap's share of
 * the sum and the quotient (and the quotient rule). */
static void operations_sinc(const rb_filter *f, double ops[2])
{
    rb_window_operations(f->p, ops);
    ops[0] += 20 + 4 + (f->by_sum != 0) * 2;
    ops[1] += 26 + 9 + (f->by_sum != 0) * 5;
}

/* The lattice families (issue 28): box splines whose directions are their lattice's nearest
 * neighbours (rb_lattice_box), as the polynomial pieces the kernels evaluate, made once from
 * de Boor's recurrence (rb_box_make_pieces) between their knot planes. A centred spline's knots
 * are the sums of +-xi/2: for BCC's directions the planes x_i +- x_j in Z, for FCC's x_i in Z/2
 * and x +- y +- z in Z/2. */
typedef struct {
    const char *family;
    int planes;
    double normal[RB_BOX_MAX_PLANES][3];
    double *table; /* made on first use, kept to the end */
    size_t words;
} box_family;

#define BCC_PLANES 6, {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}}
#define FCC_PLANES                                                                            \
    7, {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {2, 2, 2}, {2, 2, -2}, {2, -2, 2}, {2, -2, -2}}

static box_family bcc_quintic = {"bcc-quintic", BCC_PLANES, NULL, 0};
static box_family fcc_six = {"fcc-six", FCC_PLANES, NULL, 0};

static size_t box_table(box_family *b, const double **values)
{
    if (!b->table) {
        const rb_family_info *info = rb_family(rb_family_find(b->family));
        rb_box box = rb_lattice_box(info->lattice, info->box_copies);
        b->words = rb_box_make_pieces(&box, 1.0 / rb_lattice_cosets(info->lattice), b->planes,
                                      (const double(*)[3])b->normal, &b->table);
    }
    *values = b->table;
    return b->words;
}

static size_t table_bcc_quintic(const double *p, const double **values)
{
    return (void)p, box_table(&bcc_quintic, values);
}
static size_t table_fcc_six(const double *p, const double **values)
{
    return (void)p, box_table(&fcc_six, values);
}

/* Trilinear interpolation on BCC and FCC (Domonkos & Csébfalvi 2010) as DC-splines: BCC is a
 * quarter, FCC a half of the CC lattice of spacing h/2; each missing point takes the mean of its
 * lattice neighbours h/2 away (BCC: two, along one axis; FCC: six), then the fine lattice is
 * interpolated trilinearly: the tensor tent of half width h/2 (the box spline of (h/2) e_a,
 * each twice), taps at 0 and at (h/2)(+-e_a): 1/4 and 1/8 on BCC (density 2 of the fine 8),
 * 1/2 and 1/12 on FCC (4 of 8). */
#define TRILINEAR_DC(centre, side)                                                            \
    {{6, {{0.5, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0.5, 0}, {0, 0, 0.5}, {0, 0, 0.5}}},          \
     7,                                                                                       \
     {{0, 0, 0}, {0.5, 0, 0}, {-0.5, 0, 0}, {0, 0.5, 0}, {0, -0.5, 0}, {0, 0, 0.5}, {0, 0, -0.5}}, \
     {centre, side, side, side, side, side, side}}
static const rb_lattice_spline bcc_trilinear = TRILINEAR_DC(0.25, 0.125);
static const rb_lattice_spline fcc_trilinear = TRILINEAR_DC(0.5, 1.0 / 12);

/* The tensor-product cubic B-spline on BCC with the quasi-interpolating filter (7/3) delta -
 * (1/6) sum over the 8 nearest BCC points (rb_box_bcc_cubic): the box spline of the axes, each
 * four times. */
static const rb_lattice_spline bcc_cubic = {
    {12, {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0},
          {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}}},
    9,
    {{0, 0, 0}, {0.5, 0.5, 0.5}, {0.5, 0.5, -0.5}, {0.5, -0.5, 0.5}, {0.5, -0.5, -0.5},
     {-0.5, 0.5, 0.5}, {-0.5, 0.5, -0.5}, {-0.5, -0.5, 0.5}, {-0.5, -0.5, -0.5}},
    {7.0 / 3, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6}};

/* A tap of the pieces: |x| sorted (9), each plane family's floor and index (6), Horner's rule
 * over the terms (with the gradient, three partials more a term). */
static void operations_box_pieces(const rb_filter *f, double ops[2])
{
    double degree = f->table[RB_BOX_W_DEGREE], planes = f->table[RB_BOX_W_PLANES];
    double terms = RB_BOX_TERMS((int)degree);
    ops[0] = 9 + 6 * planes + terms;
    ops[1] = 9 + 6 * planes + 4 * terms;
}

/* The family table: one entry a family, in the order `list` prints them. A new family is one
 * entry here and its profile function in kernels/profiles.h. */
static const rb_family_info families[] = {
    {
        .name = "tent",
        RB_PROFILE_OF(rb_profile_tent),
        .title = "trilinear",
        .section = "4.1",
        .nparams = 1,
        .params = {WEIGHTS},
        .support_text = "radius 1; weights=8bit: the fraction rounded to 1/256, as the texture\n"
                        "          unit's trilinear fetch (the derivative along its axis stays\n"
                        "          the difference of the two samples); weights=texture: the\n"
                        "          device's own trilinear fetch (an image3d_t, linear filtering)",
        .radius = 1,
        .norm = norm_one,
        .tap_operations = {1, 2},
        .tap_terms = tap_terms_linear,
    },
    {
        .name = "cubic",
        RB_PROFILE_OF(rb_profile_cubic),
        .title = "BC-family cubic (Mitchell-Netravali)",
        .section = "4.1",
        .nparams = 2,
        .params = {{"B", 1.0 / 3, -INFINITY, INFINITY, "0..1", NULL, NULL, NULL, RB_ROLE_NONE},
                   {"C", 1.0 / 3, -INFINITY, INFINITY, "0..1", NULL, NULL, NULL, RB_ROLE_NONE}},
        .radius = 2,
        .norm = norm_one,
        .tap_operations = {3, 5},
        .tap_terms = tap_terms_cubic,
    },
    {
        .name = "gauss",
        RB_PROFILE_OF(rb_profile_gauss),
        .title = "truncated Gaussian",
        .section = "4.1",
        .nparams = 2,
        .params = {{"sigma", 0.5, 0.1, INFINITY, NULL, NULL, NULL,
                    "below 0.1 untested (the metrics' panels, 5 sigma wide, resolve a narrow "
                    "Gaussian too: S and P within 3e-15 of the closed form at 0.01)", RB_ROLE_NONE},
                   RADIUS(2.5)},
        .breaks = breaks_gauss,
        .norm = norm_gauss,
        .tap_terms = tap_terms_fit,
        .tap_operations = {12, 14},
    },
    {
        .name = "cosbell",
        RB_PROFILE_OF(rb_profile_cosbell),
        .title = "cosine bell",
        .section = "4.1",
        .nparams = 1,
        .params = {RADIUS(1.5)},
        .norm = norm_cosbell,
        .tap_terms = tap_terms_fit,
        .tap_operations = {12, 15},
    },
    {
        .name = "wsinc",
        RB_PROFILE_OF(rb_profile_wsinc),
        .title = "cosine-windowed sinc",
        .section = "4.1",
        .nparams = 1,
        .params = {RADIUS(4)},
        .tap_operations = {25, 36},
        .tap_terms = tap_terms_fit,
    },
    {
        .name = "rcosbell",
        .symmetry = RB_SPHERICAL,
        RB_PROFILE_OF(rb_profile_cosbell),
        .title = "rotated cosine bell",
        .section = "4.2",
        .nparams = 1,
        .params = {RADIUS(1.5)},
        .norm = norm_rcosbell,
        .tap_operations = {16, 23},
    },
    {
        .name = "w3sinc",
        .symmetry = RB_SPHERICAL,
        RB_PROFILE_OF(rb_profile_w3sinc),
        .title = "windowed 3-sinc",
        .section = "4.2",
        .nparams = 2,
        .params = {RADIUS(4), {"form", 0, 0, 0, NULL, w3sinc_forms, NULL, NULL, RB_ROLE_NONE}},
        .tap_operations = {35, 48},
    },
    {
        .name = "passband",
        RB_PROFILE_OF(rb_profile_passband),
        .title = "pass-band optimal (Hsu & Marzetta, Carlbom)",
        .section = "4.3",
        .nparams = 3,
        .params = {{"n", 5, 2, 15, NULL, NULL, NULL, NULL, RB_ROLE_NONE},
                   {"fm", 0.3, 0, 0.5, NULL, NULL, NULL, NULL, RB_ROLE_NONE},
                   {"offsets", 64, 63, 512, NULL, NULL, NULL, NULL, RB_ROLE_NONE}},
        .support = support_passband,
        .breaks = breaks_passband,
        .support_text =
            "n odd, 3..15; fm below 0.5; offsets whole, 64..512; support [-(n-1)/2, (n+1)/2);\n"
            "          designed by GLPK (paper studies n=5,fm=0.3 and n=9,fm=0.4)",
        .check = check_passband,
        .table = table_passband,
        .tap_operations = {10, 10},
        .tap_rows = 1,
    },
    {
        .name = "bspline",
        RB_PROFILE_OF(rb_profile_pieces),
        .title = "B-spline of degree n (Unser 1999; Thevenaz, Blu & Unser 2000)",
        .section = "beyond the paper (SPEC 15)",
        .nparams = 3,
        .params = {{"n", 3, -1, RB_SPLINE_MAX_DEGREE, NULL, NULL, NULL, NULL, RB_ROLE_NONE},
                   PREFILTER(0), WEIGHTS},
        .support_text =
            "n whole, 0..7; support (n+1)/2; prefilter=yes: interpolating (the cardinal\n"
            "          spline), reconstructs as the B-spline of samples prefiltered once (exact\n"
            "          inverse of the sampled B-spline for the edge mode); weights=8bit (n=3):\n"
            "          the 8 linear fetches of Sigg & Hadwiger (GPU Gems 2, ch. 20), each\n"
            "          fraction rounded to 1/256 as the texture unit holds it; weights=texture\n"
            "          (n=3): those fetches by the device's own texture unit",
        .norm = norm_one,
        .check = check_bspline,
        .table = rb_bspline_table,
        .support = rb_pieces_support,
        .breaks = rb_pieces_breaks,
        .poles = rb_bspline_poles,
        .operations = operations_pieces,
        .tap_terms = tap_terms_pieces,
    },
    {
        .name = "omoms",
        RB_PROFILE_OF(rb_profile_pieces),
        .title = "o-MOMS, optimal maximal order and minimal support (Blu, Thevenaz & Unser 2001)",
        .section = "beyond the paper (SPEC 15)",
        .nparams = 2,
        .params = {{"n", 3, 2, 5, NULL, NULL, NULL, NULL, RB_ROLE_NONE},
                   PREFILTER(1)},
        .support_text =
            "n 3 or 5; interpolating: reconstructs as the o-MOMS kernel (support (n+1)/2)\n"
            "          on samples prefiltered once",
        .norm = norm_one,
        .check = check_omoms,
        .table = rb_omoms_table,
        .support = rb_pieces_support,
        .breaks = rb_pieces_breaks,
        .poles = rb_omoms_poles,
        .operations = operations_pieces,
        .tap_terms = tap_terms_pieces,
    },
    {
        .name = "sinc",
        RB_PROFILE_OF(rb_profile_sinc),
        .title = "windowed sinc (VTK vtkImageSincInterpolator, ITK, libplacebo)",
        .section = "beyond the paper (SPEC 15)",
        .nparams = 4,
        .params = {RADIUS(3),
                   {"window", 0, 0, 0, NULL, rb_window_names, NULL, NULL, RB_ROLE_NONE},
                   {"alpha", 3, 0, 20, NULL, NULL, "window=kaiser", NULL, RB_ROLE_NONE},
                   NORM},
        .check = check_sinc,
        .table = rb_window_table,
        .operations = operations_sinc,
        .tap_terms = tap_terms_fit,
    },
    {
        .name = "spline",
        RB_PROFILE_OF(rb_profile_pieces),
        .title = "Panorama-Tools spline (libplacebo spline16, spline36, spline64)",
        .section = "beyond the paper (SPEC 15)",
        .nparams = 1,
        .params = {{"n", 36, 15, 64, NULL, NULL, NULL, NULL, RB_ROLE_NONE}},
        .support_text = "n 16, 36 or 64 (the taps of a 2D image); support 2, 3 or 4",
        .check = check_panorama,
        .table = rb_panorama_table,
        .support = rb_pieces_support,
        .breaks = rb_pieces_breaks,
        .operations = operations_pieces,
        .tap_terms = tap_terms_pieces,
    },
    {
        .name = "bcc-linear",
        RB_BOX_OF(RB_LATTICE_BCC, 1, rb_box_bcc_linear),
        .title = "linear box spline on BCC, four directions (Entezari, Van De Ville & Moller 2008)",
        .section = "beyond the paper (SPEC 17)",
        .support_text = "on the bcc lattice; C0, interpolating; radius 1 (h, the cubic spacing)",
        .radius = 1,
        .norm = norm_one,
        .tap_operations = {10, 16}, /* |x| 3, the smallest 3, the sum 3, the select; signs */
    },
    {
        .name = "bcc-trilinear",
        RB_BOX_OF(RB_LATTICE_BCC, 0, rb_box_bcc_trilinear),
        .spline = &bcc_trilinear,
        .title = "trilinear interpolation on BCC, a DC-spline (Domonkos & Csebfalvi 2010)",
        .section = "beyond the paper (SPEC 17)",
        .support_text = "on the bcc lattice; C0, interpolating: the lattice of spacing h/2 of\n"
                        "          which BCC is a quarter, each missing point the mean of its two BCC\n"
                        "          neighbours along an axis, interpolated trilinearly; radius 1 (h)",
        .radius = 1,
        .norm = norm_one,
        .tap_operations = {40, 60}, /* seven tent products; their gradients */
    },
    {
        .name = "bcc-quintic",
        RB_BOX_OF(RB_LATTICE_BCC, 2, rb_box_pieces),
        .title = "quintic box spline on BCC, the four directions twice (Entezari et al. 2008)",
        .section = "beyond the paper (SPEC 17)",
        .nparams = 1,
        .params = {PREFILTER(0)},
        .support_text = "on the bcc lattice; C2, approximation order 2; radius 2 (h);\n"
                        "          prefilter=yes: interpolating, order 4 (the samples made into\n"
                        "          coefficients by the inverse of the sampled spline on the lattice)",
        .radius = 2,
        .norm = norm_one,
        .table = table_bcc_quintic,
        .operations = operations_box_pieces,
    },
    {
        .name = "bcc-cubic",
        RB_BOX_OF(RB_LATTICE_BCC, 0, rb_box_bcc_cubic),
        .spline = &bcc_cubic,
        .title = "tensor-product cubic B-spline on BCC, quasi-interpolating (after Csebfalvi 2010)",
        .section = "beyond the paper (SPEC 17)",
        .support_text = "on the bcc lattice; C2, approximation order 4, not interpolating: the\n"
                        "          tricubic B-spline of knots h on both cosets, the samples filtered\n"
                        "          by (7/3) delta - (1/6) (the 8 nearest); radius 2.5 (h)",
        .radius = 2.5,
        .norm = norm_one,
        .tap_operations = {100, 155}, /* nine cubic B-splines (10, their slopes 5), products */
    },
    {
        .name = "fcc-trilinear",
        RB_BOX_OF(RB_LATTICE_FCC, 0, rb_box_fcc_trilinear),
        .spline = &fcc_trilinear,
        .title = "trilinear interpolation on FCC, a DC-spline (Domonkos & Csebfalvi 2010)",
        .section = "beyond the paper (SPEC 17)",
        .support_text = "on the fcc lattice; C0, interpolating: the lattice of spacing h/2 of\n"
                        "          which FCC is a half, each missing point the mean of its six FCC\n"
                        "          neighbours, interpolated trilinearly; radius 1 (h)",
        .radius = 1,
        .norm = norm_one,
        .tap_operations = {40, 60}, /* seven tent products; their gradients */
    },
    {
        .name = "fcc-six",
        RB_BOX_OF(RB_LATTICE_FCC, 1, rb_box_pieces),
        .title = "six-direction box spline on FCC (Kim, Entezari & Peters 2008)",
        .section = "beyond the paper (SPEC 17)",
        .nparams = 1,
        .params = {PREFILTER(0)},
        .support_text = "on the fcc lattice; C1, approximation order 2; radius 1 (h);\n"
                        "          prefilter=yes: interpolating, order 3, as bcc-quintic's",
        .radius = 1,
        .norm = norm_one,
        .table = table_fcc_six,
        .operations = operations_box_pieces,
    },
};

/* The aliases: names for filters, each by its canonical spec (test_filters formats every one
 * back to its text). */
static const rb_alias_info aliases[] = {
    {"trilinear", "tent"},
    {"catmull-rom", "cubic:B=0,C=0.5"},
    {"mitchell", "cubic:B=0.3333333333333333,C=0.3333333333333333"},
    {"cubic-prefiltered", "bspline:n=3,prefilter=yes"},
    {"tent-texture", "tent:weights=texture"},
    {"bspline-texture", "bspline:n=3,weights=texture"},
    {"cubic-prefiltered-texture", "bspline:n=3,prefilter=yes,weights=texture"},
    {"lanczos2", "sinc:r=2"},
    {"lanczos3", "sinc:r=3"},
    {"lanczos4", "sinc:r=4"},
    {"spline16", "spline:n=16"},
    {"spline36", "spline:n=36"},
    {"spline64", "spline:n=64"},
};

int rb_family_count(void) { return (int)RB_COUNT(families); }

const char *rb_family_name(int family) { return families[family].name; }

const rb_family_info *rb_family(int family) { return &families[family]; }

int rb_family_find(const char *name)
{
    for (int i = 0; i < rb_family_count(); i++)
        if (strcmp(families[i].name, name) == 0) return i;
    return -1;
}

int rb_family_symmetry(int family) { return families[family].symmetry; }

int rb_family_lattice(int family) { return families[family].lattice; }

real rb_profile(const rb_filter *f, real x, real *dh) { return families[f->family].profile(x, f, dh); }

real rb_box_weight(const rb_filter *f, real x, real y, real z, real *grad)
{
    return families[f->family].box(x, y, z, f->table, grad);
}

rb_lattice_spline rb_family_spline(int family)
{
    const rb_family_info *info = &families[family];
    if (info->spline) return *info->spline;
    rb_lattice_spline s = {rb_lattice_box(info->lattice, info->box_copies), 1, {{0, 0, 0}}, {1}};
    return s;
}

static int parse_filter(const char *text, rb_filter *f);

/* The alias's filter, labelled by it, into f; parse_filter's status (test_filters parses every
 * alias, so only a table that cannot be made fails). */
static int alias_filter(const rb_alias_info *alias, rb_filter *f)
{
    int st = parse_filter(alias->spec, f);
    snprintf(f->label, sizeof f->label, "%s", alias->name);
    return st;
}

rb_filter rb_alias_filter(const rb_alias_info *alias)
{
    rb_filter f = {.family = -1};
    if (alias_filter(alias, &f)) f.family = -1;
    return f;
}

rb_filter rb_family_default(int family)
{
    const rb_family_info *info = &families[family];
    double p[RB_MAX_PARAMS] = {0};
    for (int k = 0; k < info->nparams; k++) p[k] = info->params[k].def;
    return rb_filter_make(family, p);
}

int rb_family_role(int family, int role)
{
    for (int i = 0; i < families[family].nparams; i++)
        if (families[family].params[i].role == role) return i;
    return -1;
}

const rb_alias_info *rb_aliases(int *count)
{
    *count = (int)RB_COUNT(aliases);
    return aliases;
}

static double profile_at(double x, const void *ctx)
{
    double dh;
    return rb_profile(ctx, x, &dh);
}

static double radial_moment(double r, const void *ctx) { return 4 * RB_PI * r * r * profile_at(r, ctx); }

rb_breaks rb_filter_breaks(const rb_filter *f)
{
    rb_breaks b = rb_breaks_every(1);
    if (families[f->family].breaks) families[f->family].breaks(f, &b);
    if (f->by_sum != 0) { /* the sum's terms h(x - m) start and stop at c -+ r + m (the
                             sincs': 1 + 2 phases of RB_BREAK_PHASES) */
        rb_breaks_add(&b, f->center - f->radius);
        rb_breaks_add(&b, f->center + f->radius);
    }
    return b;
}

/* 1 / integral, by quadrature on the panels where the profile is smooth (radially, half a
 * sample at most). */
static double norm_by_quadrature(const rb_filter *f)
{
    rb_breaks b = rb_filter_breaks(f);
    if (rb_family_symmetry(f->family) == RB_SPHERICAL) {
        b = rb_breaks_finer(b, 0.5);
        return 1 / rb_integrate(radial_moment, f, 0, f->radius, &b);
    }
    return 1 / rb_integrate(profile_at, f, f->center - f->radius, f->center + f->radius, &b);
}

/* Whether parameter i applies with the values p (its only_with condition holds). */
static int param_applies(const rb_family_info *info, int i, const double *p)
{
    const char *cond = info->params[i].only_with;
    if (!cond) return 1;
    size_t klen = strcspn(cond, "=");
    for (int k = 0; k < info->nparams; k++) {
        const rb_param_info *other = &info->params[k];
        if (strlen(other->key) == klen && strncmp(other->key, cond, klen) == 0)
            return other->choices && strcmp(other->choices[(int)p[k]], cond + klen + 1) == 0;
    }
    return 0;
}

/* The value of the family's parameter with a role (a choice's index), or def without one. */
static double role_value(int family, int role, const double *p, double def)
{
    int i = rb_family_role(family, role);
    return i >= 0 ? p[i] : def;
}

/* The weights mode (WEIGHTS_*) of the values. */
static int weights_mode(int family, const double *p)
{
    return (int)role_value(family, RB_ROLE_WEIGHTS, p, WEIGHTS_EXACT);
}

int rb_filter_texture(const rb_filter *f) { return weights_mode(f->family, f->p) == WEIGHTS_TEXTURE; }

int rb_filter_weights_exact(const rb_filter *f) { return weights_mode(f->family, f->p) == WEIGHTS_EXACT; }

rb_filter rb_filter_make(int family, const double *p)
{
    const rb_family_info *info = &families[family];
    rb_filter f = {.family = family};
    for (int i = 0; i < info->nparams; i++) f.p[i] = p[i];
    if (info->table) info->table(p, &f.table);
    if (info->support) info->support(&f, &f.radius, &f.center);
    else f.radius = role_value(family, RB_ROLE_RADIUS, p, info->radius);
    f.by_sum = role_value(family, RB_ROLE_NORM, p, 0) == 1;
    f.fetch = weights_mode(family, p) == WEIGHTS_8BIT ? 256 : 0;
    f.norm = f.by_sum      ? 1
             : info->norm ? info->norm(p)
             : info->table && !f.table ? NAN
                                       : norm_by_quadrature(&f);
    return f;
}

void rb_lattice_families(int lattice, char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    if (lattice == RB_LATTICE_CC) {
        snprintf(buf, size, "the families of `reconbench list` not on bcc or fcc, and exact");
        return;
    }
    for (int i = 0; i < rb_family_count() && used < size; i++)
        if (families[i].lattice == lattice)
            used += (size_t)snprintf(buf + used, size - used, "%s, ", families[i].name);
    if (used < size) snprintf(buf + used, size - used, "exact");
}

static void family_names(char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < rb_family_count() && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s", i ? ", " : "", families[i].name);
    for (size_t i = 0; i < RB_COUNT(aliases) && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, ", %s", aliases[i].name);
}

static void param_keys(const rb_family_info *info, char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < info->nparams && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s", i ? ", " : "",
                                 info->params[i].key);
    if (info->nparams == 0) snprintf(buf, size, "no parameters");
}

static void domain_text(const rb_param_info *pi, char *buf, size_t size)
{
    if (pi->choices) {
        size_t used = 0;
        for (int i = 0; pi->choices[i] && used < size; i++)
            used += (size_t)snprintf(buf + used, size - used, "%s%s", i ? "|" : "", pi->choices[i]);
    } else if (isinf(pi->lo) && isinf(pi->hi)) {
        snprintf(buf, size, "any finite number");
    } else if (isinf(pi->hi)) {
        snprintf(buf, size, "%s %s %g", pi->key, pi->below_lo ? ">=" : ">", pi->lo);
    } else {
        snprintf(buf, size, "%g %s %s <= %g", pi->lo, pi->below_lo ? "<=" : "<", pi->key, pi->hi);
    }
}

static int parse_param(const rb_param_info *pi, const char *text, const char *spec, double *out)
{
    char domain[128];
    domain_text(pi, domain, sizeof domain);
    if (pi->choices) {
        for (int i = 0; pi->choices[i]; i++) {
            if (strcmp(pi->choices[i], text) == 0) {
                *out = i;
                return RB_OK;
            }
        }
        rb_error("bad value '%s' for %s in '%s' (allowed: %s)", text, pi->key, spec, domain);
        return RB_ERR_INPUT;
    }
    if (rb_parse_double(text, pi->key, spec, out)) return RB_ERR_INPUT;
    if (!((pi->below_lo ? *out >= pi->lo : *out > pi->lo) && *out <= pi->hi)) {
        rb_error("%s=%s out of range in '%s' (allowed: %s%s%s)", pi->key, text, spec, domain,
                 pi->below_lo && *out < pi->lo ? ": " : "",
                 pi->below_lo && *out < pi->lo ? pi->below_lo : "");
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static int parse_alias(rb_spec *spec, rb_filter *f)
{
    for (size_t i = 0; i < RB_COUNT(aliases); i++) {
        if (strcmp(aliases[i].name, spec->name) != 0) continue;
        if (spec->count) {
            rb_error("alias '%s' takes no parameters in '%s' (it is %s; change that spec instead)",
                     aliases[i].name, spec->text, aliases[i].spec);
            return RB_ERR_INPUT;
        }
        return alias_filter(&aliases[i], f);
    }
    char names[512];
    family_names(names, sizeof names);
    rb_error("unknown filter '%s' in '%s' (known: %s)", spec->name, spec->text, names);
    return RB_ERR_INPUT;
}

static int parse_filter(const char *text, rb_filter *f)
{
    rb_spec spec;
    if (rb_spec_split(text, "filter", &spec)) return RB_ERR_INPUT;
    int family = rb_family_find(spec.name);
    if (family < 0) return parse_alias(&spec, f);
    const rb_family_info *info = &families[family];
    double p[RB_MAX_PARAMS] = {0};
    int given[RB_MAX_PARAMS] = {0};
    for (int i = 0; i < info->nparams; i++) {
        const char *value = rb_spec_take(&spec, info->params[i].key);
        p[i] = info->params[i].def;
        given[i] = value != NULL;
        if (value && parse_param(&info->params[i], value, text, &p[i])) return RB_ERR_INPUT;
    }
    char keys[128];
    param_keys(info, keys, sizeof keys);
    if (rb_spec_check_used(&spec, keys) || (info->check && info->check(p, text)))
        return RB_ERR_INPUT;
    for (int i = 0; i < info->nparams; i++) {
        if (given[i] && !param_applies(info, i, p)) {
            rb_error("%s applies only with %s, in '%s'", info->params[i].key,
                     info->params[i].only_with, text);
            return RB_ERR_INPUT;
        }
    }
    *f = rb_filter_make(family, p);
    return info->table && !f->table ? RB_ERR_RUNTIME : RB_OK;
}

int rb_filter_parse(const char *text, rb_filter *f)
{
    int st = parse_filter(text, f);
    if (strlen(text) < sizeof f->label) strcpy(f->label, text); /* longer: the canonical spec */
    return st;
}

const char *rb_filter_label(const rb_filter *f, char *buf, size_t size)
{
    if (f->label[0]) return f->label;
    rb_filter_format(f, buf, size);
    return buf;
}

void rb_filter_write_columns(FILE *fp, const rb_filter *f)
{
    char spec[256], label[256];
    rb_filter_format(f, spec, sizeof spec);
    rb_csv_field(fp, spec);
    fputc(',', fp);
    rb_csv_field(fp, rb_filter_label(f, label, sizeof label));
}

void rb_filter_format(const rb_filter *f, char *buf, size_t size)
{
    const rb_family_info *info = &families[f->family];
    size_t used = (size_t)snprintf(buf, size, "%s", info->name);
    char sep = ':';
    for (int i = 0; i < info->nparams && used < size; i++) {
        const rb_param_info *pi = &info->params[i];
        char value[32];
        if (!param_applies(info, i, f->p)) continue;
        if (pi->choices) {
            if (f->p[i] == pi->def) continue;
            snprintf(value, sizeof value, "%s", pi->choices[(int)f->p[i]]);
        } else {
            rb_format_double(value, sizeof value, f->p[i]);
        }
        used += (size_t)snprintf(buf + used, size - used, "%c%s=%s", sep, pi->key, value);
        sep = ',';
    }
}

double rb_filter_value3(const rb_filter *f, double x, double y, double z, double *grad)
{
    double d[3], w[3], c[3] = {x, y, z};
    if (rb_family_symmetry(f->family) == RB_BOX) return rb_box_weight(f, x, y, z, grad);
    if (rb_family_symmetry(f->family) == RB_SPHERICAL) {
        double r = sqrt(x * x + y * y + z * z), dw;
        double h = rb_filter_weight(f, r, &dw);
        for (int i = 0; i < 3; i++) grad[i] = r > 0 ? dw * c[i] / r : 0;
        return h;
    }
    for (int i = 0; i < 3; i++) w[i] = rb_filter_weight(f, c[i], &d[i]);
    grad[0] = d[0] * w[1] * w[2];
    grad[1] = w[0] * d[1] * w[2];
    grad[2] = w[0] * w[1] * d[2];
    return w[0] * w[1] * w[2];
}

void rb_print_wrapped(FILE *out, const char *first, int indent, const char *text)
{
    fprintf(out, "%-*s", indent, first);
    if (!*text) fputc('\n', out);
    while (*text) {
        int room = 88 - indent, n = (int)strlen(text);
        if (n > room) {
            n = room;
            while (n > 0 && text[n] != ' ') n--;
            if (n == 0) n = room;
        }
        fprintf(out, "%.*s\n", n, text);
        text += n;
        while (*text == ' ') text++;
        if (*text) fprintf(out, "%*s", indent, "");
    }
}

void rb_filter_list(FILE *out)
{
    fprintf(out, "Filter families (spec: family[:key=value,...]; radius in sample spacings):\n\n");
    for (int i = 0; i < rb_family_count(); i++) {
        const rb_family_info *info = &families[i];
        static const char *const symmetries[] = {"separable", "spherical", "a 3D weight"};
        fprintf(out, "%-9s %s, %s, %s%s\n", info->name, info->title, symmetries[info->symmetry],
                isdigit((unsigned char)info->section[0]) ? "paper section " : "", info->section);
        for (int k = 0; k < info->nparams; k++) {
            const rb_param_info *pi = &info->params[k];
            char def[32], domain[128];
            domain_text(pi, domain, sizeof domain);
            if (pi->choices) snprintf(def, sizeof def, "%s", pi->choices[(int)pi->def]);
            else rb_format_double(def, sizeof def, pi->def);
            fprintf(out, "          %-6s default %-20s domain %s%s%s%s%s\n", pi->key, def, domain,
                    pi->paper ? ", paper studies " : "", pi->paper ? pi->paper : "",
                    pi->only_with ? ", only with " : "", pi->only_with ? pi->only_with : "");
            if (pi->below_lo) rb_print_wrapped(out, "", 17, pi->below_lo);
        }
        if (info->support_text) fprintf(out, "          %s\n", info->support_text);
        else if (rb_family_role(i, RB_ROLE_RADIUS) >= 0)
            fprintf(out, "          radius = %s\n", info->params[rb_family_role(i, RB_ROLE_RADIUS)].key);
        else fprintf(out, "          radius %g\n", info->radius);
    }
    fprintf(out, "\nAliases:\n");
    for (size_t i = 0; i < RB_COUNT(aliases); i++) {
        char spec[128];
        rb_filter f = rb_alias_filter(&aliases[i]);
        rb_filter_format(&f, spec, sizeof spec);
        fprintf(out, "  %-12s = %s\n", aliases[i].name, spec);
    }
    fprintf(out, "\nPseudo-filter:\n  %-12s   the analytic signal of the volume itself (probe only)\n",
            "exact");
}

static size_t table_length(const rb_filter *f)
{
    const double *values;
    if (!families[f->family].table || !f->table) return 0;
    return families[f->family].table(f->p, &values);
}

/* The index of a prefiltered family's prefilter parameter, when the filter has it on. */
static int prefiltered(const rb_filter *f)
{
    int i = rb_family_role(f->family, RB_ROLE_PREFILTER);
    return i >= 0 && f->p[i] != 0 ? i : -1;
}

int rb_filter_kernel(const rb_filter *f, rb_filter *kernel)
{
    int i = prefiltered(f);
    *kernel = *f;
    if (i < 0) return RB_OK;
    double p[RB_MAX_PARAMS];
    memcpy(p, f->p, sizeof p);
    p[i] = 0;
    *kernel = rb_filter_make(f->family, p);
    if (families[f->family].table && !kernel->table) {
        rb_error("out of memory for the table of a kernel filter");
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

int rb_filter_poles(const rb_filter *f, double *poles)
{
    const rb_family_info *info = &families[f->family];
    return prefiltered(f) < 0 || !info->poles ? 0 : info->poles(f->p, poles);
}

int rb_filter_prefiltered(const rb_filter *f)
{
    double poles[RB_MAX_POLES];
    return prefiltered(f) >= 0 && (families[f->family].symmetry == RB_BOX || rb_filter_poles(f, poles) > 0);
}

void rb_filter_tap_operations(const rb_filter *f, double ops[2])
{
    const rb_family_info *info = &families[f->family];
    int terms = rb_filter_tap_terms(f);
    if (terms) { /* the kernels' form: psi, then Horner's rule (its derivative's alongside) */
        ops[0] = terms + (f->by_sum != 0) * 2;
        ops[1] = 2 * terms - 1 + (f->by_sum != 0) * 5;
    } else if (info->operations) {
        info->operations(f, ops);
    } else {
        ops[0] = info->tap_operations[0];
        ops[1] = info->tap_operations[1];
    }
}

long rb_filter_axis_taps(const rb_filter *f) { return (long)ceil(2 * f->radius); }

long rb_filter_taps(const rb_filter *f)
{
    rb_filter kernel;
    if (rb_filter_kernel(f, &kernel)) return -1; /* a table error: test_filters parses all */
    long n = rb_filter_axis_taps(&kernel);
    return rb_lattice_cosets(families[f->family].lattice) * n * n * n;
}

/* The polynomial through (x[j], y[j]), j < n, as coefficients c[k] of x^k: Newton's divided
 * differences (y overwritten), expanded by Horner's rule. */
static void interpolate(const double *x, double *y, int n, double *c)
{
    for (int j = 1; j < n; j++)
        for (int i = n - 1; i >= j; i--) y[i] = (y[i] - y[i - 1]) / (x[i] - x[i - j]);
    for (int k = 0; k < n; k++) c[k] = 0;
    for (int i = n - 1; i >= 0; i--) { /* c = c (x - x_i) + y_i */
        for (int k = n - 1; k > 0; k--) c[k] = c[k - 1] - x[i] * c[k];
        c[0] = y[i] - x[i] * c[0];
    }
}

/* Tap t's weight norm h and its derivative at fraction phi. */
static double tap_weight_slope(const rb_filter *f, int t, double phi, double *slope)
{
    double h = f->norm * rb_profile(f, phi + f->center + f->radius - 1 - t, slope);
    *slope *= f->norm;
    return h;
}

/* Tap t's weight norm h(x) at fraction phi (the kernels divide a filter normalised by sum by
 * the taps' sum themselves). */
static double tap_weight(const rb_filter *f, int t, double phi)
{
    double dh;
    return tap_weight_slope(f, t, phi, &dh);
}

/* The fraction below which the last tap lies beyond the support, ceil(2r) - 2r (0 for a
 * whole 2r): each tap's reach is then smooth (or one polynomial) on [lo, 1). */
static double tap_start(const rb_filter *f, int t)
{
    int taps = (int)rb_filter_axis_taps(f);
    return t == taps - 1 ? taps - 2 * f->radius : 0;
}

/* Tap t's polynomial of `terms` terms in psi = phi - 1/2, through its weights at the Chebyshev
 * nodes of [lo, 1) (never on a knot), into c. */
static void fit_tap(const rb_filter *f, int t, int terms, double *c)
{
    double lo = tap_start(f, t), psi[RB_TAP_MAX_TERMS], y[RB_TAP_MAX_TERMS];
    for (int j = 0; j < terms; j++) {
        double phi = lo + (1 - lo) * (1 - cos((2 * j + 1) * RB_PI / (2 * terms))) / 2;
        psi[j] = phi - 0.5;
        y[j] = tap_weight(f, t, phi);
    }
    interpolate(psi, y, terms, c);
}

/* The largest difference of the taps' polynomials of `terms` terms from the profile, between
 * the nodes (201 fractions a tap), relative to the largest weight, and of their derivatives,
 * relative to the largest slope: the larger of the two. */
static double tap_fit_error(const rb_filter *f, int terms)
{
    int taps = (int)rb_filter_axis_taps(f);
    double worst[2] = {0, 0}, peak[2] = {0, 0}, c[RB_TAP_MAX_TERMS];
    for (int t = 0; t < taps; t++) {
        fit_tap(f, t, terms, c);
        double lo = tap_start(f, t);
        for (int j = 1; j < 202; j++) {
            double phi = lo + (1 - lo) * j / 202.0, psi = phi - 0.5, w = 0, d = 0, dh;
            double h = tap_weight_slope(f, t, phi, &dh);
            for (int k = terms - 1; k >= 0; k--) d = d * psi + w, w = w * psi + c[k];
            worst[0] = fmax(worst[0], fabs(w - h)), peak[0] = fmax(peak[0], fabs(h));
            worst[1] = fmax(worst[1], fabs(d - dh)), peak[1] = fmax(peak[1], fabs(dh));
        }
    }
    return peak[0] > 0 && peak[1] > 0 ? fmax(worst[0] / peak[0], worst[1] / peak[1]) : INFINITY;
}

/* The terms of f's tap polynomials (0: none), and whether they are the profile exactly (a
 * piecewise polynomial's) or a fit within RB_TAP_FIT_TOLERANCE, values and slopes (a smooth
 * profile's; the
 * fewest terms that reach it, none where 16 do not: a steep Kaiser window on a short support,
 * a Gaussian much narrower than a sample). */
static int plan_taps(const rb_filter *f, int *exact)
{
    const rb_family_info *info = &families[f->family];
    *exact = 0;
    if (!info->tap_terms || rb_filter_axis_taps(f) > RB_TAP_STRIDE) return 0; /* not a cardinal
                                          spline's own wide profile (kernels take its B-spline) */
    int terms = info->tap_terms(f);
    if (terms != RB_TAP_FIT) return *exact = f->by_sum == 0, *exact ? terms : 0;
    for (terms = RB_TAP_MIN_FIT; terms <= RB_TAP_MAX_TERMS; terms++)
        if (tap_fit_error(f, terms) <= RB_TAP_FIT_TOLERANCE) return terms;
    return 0;
}

/* The words that, with the family and the table, define a filter: the first of its words. */
static void head_words(const rb_filter *f, double *words)
{
    words[RB_FW_RADIUS] = f->radius;
    words[RB_FW_CENTER] = f->center;
    words[RB_FW_NORM] = f->norm;
    words[RB_FW_BY_SUM] = f->by_sum;
    words[RB_FW_FETCH] = f->fetch;
    for (int i = 0; i < RB_MAX_PARAMS; i++) words[RB_FW_PARAM + i] = f->p[i];
}

/* A plan made (a fit's costs 1-2 ms), keyed on all that plan_taps reads: the family, the
 * table (interned: equal tables, one address) and the head words, so a filter whose fields
 * change after it was made is planned anew, never by a stale plan. */
typedef struct plan_memo {
    struct plan_memo *next;
    int family, terms, exact;
    const double *table;
    double head[RB_FILTER_WORDS];
} plan_memo;

static plan_memo *plans; /* reachable to the end: not a leak */

/* plan_taps once a filter: each caller (build options, words, operations) asks again. */
static int tap_plan(const rb_filter *f, int *exact)
{
    plan_memo key = {.family = f->family, .table = f->table};
    head_words(f, key.head);
    for (plan_memo *m = plans; m; m = m->next)
        if (m->family == key.family && m->table == key.table &&
            memcmp(m->head, key.head, sizeof key.head) == 0)
            return *exact = m->exact, m->terms;
    key.terms = plan_taps(f, &key.exact);
    plan_memo *m = malloc(sizeof *m);
    if (m) *m = key, m->next = plans, plans = m; /* out of memory: planned again next time */
    return *exact = key.exact, key.terms;
}

int rb_filter_tap_terms(const rb_filter *f)
{
    int exact;
    return tap_plan(f, &exact);
}

int rb_filter_tap_exact(const rb_filter *f)
{
    int exact;
    return tap_plan(f, &exact) && exact;
}

void rb_filter_tap_table(const rb_filter *f, double *a)
{
    int terms = rb_filter_tap_terms(f), taps = (int)rb_filter_axis_taps(f);
    double c[RB_TAP_MAX_TERMS];
    for (int k = 0; k < terms * RB_TAP_STRIDE; k++) a[k] = 0;
    for (int t = 0; t < taps; t++) {
        fit_tap(f, t, terms, c);
        for (int k = 0; k < terms; k++) a[k * RB_TAP_STRIDE + t] = c[k];
    }
    a[terms * RB_TAP_STRIDE] = tap_start(f, taps - 1);
}

size_t rb_filter_word_count(const rb_filter *f)
{
    int terms = rb_filter_tap_terms(f);
    return RB_FILTER_WORDS + table_length(f) + (terms ? (size_t)terms * RB_TAP_STRIDE + 1 : 0);
}

void rb_filter_words(const rb_filter *f, double *words)
{
    head_words(f, words);
    size_t n = table_length(f); /* once: it makes the table again (a cardinal spline's, 5 ms) */
    for (size_t i = 0; i < n; i++) words[RB_FILTER_WORDS + i] = f->table[i];
    if (rb_filter_tap_terms(f)) rb_filter_tap_table(f, words + RB_FILTER_WORDS + n);
}

void rb_family_build_options(int family, int fp64, char *buf, size_t size)
{
    /* float kernels: unsuffixed literals in the shared headers stay single precision */
    const rb_family_info *info = &families[family];
    int used = info->symmetry == RB_BOX
                   ? snprintf(buf, size, "-DRB_BOX_FN=%s -DRB_LATTICE_KIND=%d ", info->box_name,
                              info->lattice)
                   : snprintf(buf, size, "-DRB_PROFILE_FN=%s ", info->profile_name);
    snprintf(buf + used, size - (size_t)used, "-DRB_SYMMETRY=%d %s", info->symmetry,
             fp64 ? "-DRB_FP64" : "-cl-single-precision-constant");
}

void rb_filter_build_options(const rb_filter *f, int fp64, char *buf, size_t size)
{
    /* RB_TAPS: the most lattice points strictly within the radius along an axis, ceil(2r) */
    int used = snprintf(buf, size, "-DRB_TAPS=%ld ", rb_filter_axis_taps(f));
    int exact, terms = tap_plan(f, &exact);
    if (terms) /* a fit is float's: double kernels weigh those taps by the profile */
        used += snprintf(buf + used, size - (size_t)used, "-DRB_TAP_POLY=%d -DRB_TAP_TABLE=%zu %s",
                         terms, RB_FILTER_WORDS + table_length(f),
                         fp64 && !exact ? "-DRB_GENERAL_WEIGHTS " : "");
    if (families[f->family].tap_rows)
        used += snprintf(buf + used, size - (size_t)used, "-DRB_TAP_ROWS ");
    rb_family_build_options(f->family, fp64, buf + used, size - (size_t)used);
}
