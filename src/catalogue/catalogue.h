/* The filter catalogue on the host (SPEC §3): family metadata, spec parsing and canonical
 * printing, normalisation. The formulas themselves are in kernels/filters.h. */
#ifndef RB_CATALOGUE_H
#define RB_CATALOGUE_H

#include "catalogue/boxspline.h"
#include "catalogue/quad.h"
#include "kernels/filters.h"

#include <stdio.h>

/* What a parameter means to the catalogue itself, beyond its family's formula: none, or
 * RB_ROLE_RADIUS (a number: the support's radius about 0), RB_ROLE_NORM (integral|sum: sum
 * divides by the taps' sum, SPEC §3), RB_ROLE_WEIGHTS (exact|8bit|texture: who forms the
 * weights), RB_ROLE_PREFILTER (no|yes: the samples made into coefficients first, SPEC §12).
 * A family has each role at most once (test_filters). */
enum { RB_ROLE_NONE, RB_ROLE_RADIUS, RB_ROLE_NORM, RB_ROLE_WEIGHTS, RB_ROLE_PREFILTER };

/* One parameter of a family. Numbers must satisfy lo < v <= hi; a parameter with choices
 * takes one of their names and is stored as its index. A parameter only_with "key=choice"
 * applies only when that other parameter has that choice: given otherwise it is an error, and
 * the canonical spec leaves it out. */
typedef struct {
    const char *key;
    double def;
    double lo, hi;
    const char *paper; /* the range the paper studies, when narrower than the domain */
    const char *const *choices;
    const char *only_with;
    /* NULL, or why values below lo fail: then lo itself is allowed (lo <= value), and the
     * reason goes into `list` and the error (where the numerics or the meaning stop) */
    const char *below_lo;
    int role; /* RB_ROLE_* */
} rb_param_info;

#define RB_MAX_POLES 3

/* A lattice family as a DC-spline (Domonkos & Csébfalvi, VMV 2010): a discrete filter of taps c_t
 * at offsets d_t (units of h; symmetric: every offset's negative is a tap of the same weight;
 * sum c_t = 1) convolved with a box spline M_Xi of integral 1, over the lattice's density rho:
 * h(x) = sum_t c_t M_Xi(x - d_t) / rho. A box-spline family is one tap, 1 at 0. */
#define RB_SPLINE_MAX_TAPS 9
typedef struct {
    rb_box box;
    int taps;
    double offset[RB_SPLINE_MAX_TAPS][3], weight[RB_SPLINE_MAX_TAPS];
} rb_lattice_spline;

/* A family of the catalogue, written with designated initialisers (a field left out is 0 or
 * NULL: separable, no parameters, no check, no table, the samples as coefficients). The
 * support is support()'s where the family has one, else [-r, r] for its radius parameter
 * (RB_ROLE_RADIUS), else the fixed radius. */
typedef struct {
    const char *name;    /* in specs: name[:key=value,...] */
    int symmetry;        /* RB_SEPARABLE, RB_SPHERICAL or RB_BOX */
    rb_profile_fn profile;    /* its profile in kernels/profiles.h, for the host */
    const char *profile_name; /* the same by name, for the kernels' build options */
    /* RB_BOX: the lattice it reconstructs on (RB_LATTICE_*; 0, CC, for every other family),
     * how many times the box spline takes each of the lattice's directions
     * (rb_lattice_direction), and its 3D weight in kernels/boxsplines.h by pointer and by name
     * (the radius: its reach along an axis, units of h) */
    int lattice, box_copies;
    rb_box_fn box;
    const char *box_name;
    /* NULL (its lattice's directions box_copies times, one tap), or the DC-spline it is */
    const rb_lattice_spline *spline;
    const char *title;   /* what the paper calls it */
    const char *section; /* paper section */
    int nparams;
    rb_param_info params[RB_MAX_PARAMS];
    double radius; /* a fixed radius */
    /* NULL, or the support [center - radius, center + radius] from the filter's parameters
     * and table (made before: radius NAN where it could not be) */
    void (*support)(const rb_filter *f, double *radius, double *center);
    /* NULL (the knots are the whole numbers), or where the profile is not smooth, from the
     * filter (its parameters and table): the quadratures of metrics and normalisation break
     * their panels there (SPEC §4) */
    void (*breaks)(const rb_filter *f, rb_breaks *b);
    const char *support_text; /* NULL, or what `list` says instead of the radius */
    double (*norm)(const double *p); /* closed-form normalisation, or NULL: quadrature */
    /* NULL, or a check of the values together (one-line message, RB_ERR_INPUT) */
    int (*check)(const double *p, const char *spec);
    /* NULL, or the table of numbers that defines the family's profile into *values (NULL, with
     * a message, when it cannot be made), returning its length */
    size_t (*table)(const double *p, const double **values);
    /* A prefiltered family (SPEC §12, its RB_ROLE_PREFILTER parameter yes): the samples are
     * first made into coefficients, by the exact inverse of the sampled kernel on the lattice
     * (rb_prefilter), whose poles (|z| < 1) poles() gives (a lattice family: no poles,
     * rb_lattice_prefilter); the kernels then convolve the coefficients with the kernel filter,
     * the same family with prefilter=no, and the filter itself (for metrics and profiles) is
     * what that amounts to on the samples. */
    int (*poles)(const double *p, double *poles);
    /* Floating-point operations to weigh one tap, for the probe's physical bound (issue 15):
     * {the weight, the weight and its derivative}, counted from the profile's formula in
     * kernels/profiles.h, an FMA or add or multiply or select-free compare 1, a divide or square
     * root 1, a sine, cosine or exponential 10 (range reduction and a degree-8 polynomial, as
     * vector maths libraries do; sine and cosine together 12). Separable: one axis's weight
     * of one tap; spherical: one tap's, with its distance. Table lookups are not counted. */
    double tap_operations[2];
    /* or, for a family whose count depends on its parameters (tap_operations then {0, 0}),
     * the same from the filter; every family has one or the other (test_filters) */
    void (*operations)(const rb_filter *f, double ops[2]);
    /* NULL, or for a piecewise polynomial whose knots fall on the ends of every tap's reach
     * (each tap's weight one polynomial of the position's fraction) the terms of those
     * polynomials: the kernels then weigh each tap by its polynomial (rb_filter_tap_table),
     * its best-known form, instead of the profile */
    int (*tap_terms)(const rb_filter *f);
    /* 1 where the table is rows of every tap's weight by the position's fraction, and their
     * slopes (the pass-band designs): the points-as-lanes kernels then take each axis's row
     * and fraction once, not the profile at every tap (-DRB_TAP_ROWS) */
    int tap_rows;
} rb_family_info;

/* tap_terms for a profile smooth on the support: its tap polynomials fitted, the fewest terms
 * from RB_TAP_MIN_FIT to RB_TAP_MAX_TERMS within RB_TAP_FIT_TOLERANCE of the largest weight
 * (below float's rounding; double kernels take the profile). */
#define RB_TAP_FIT (-1)
#define RB_TAP_MIN_FIT 6
#define RB_TAP_MAX_TERMS 16
#define RB_TAP_FIT_TOLERANCE 1e-8

/* A family's profile, by pointer and by name: .profile and .profile_name in one; and a
 * lattice family's symmetry, lattice and weight. */
#define RB_PROFILE_OF(fn) .profile = fn, .profile_name = #fn
#define RB_BOX_OF(kind, copies, fn)                                                            \
    .symmetry = RB_BOX, .lattice = kind, .box_copies = copies, .box = fn, .box_name = #fn

/* A name for a filter: its spec, canonical (rb_filter_format's, test_filters checks). */
typedef struct {
    const char *name;
    const char *spec;
} rb_alias_info;

/* The family table: how many, entry i (0 <= i < count), its name, the index of a name (-1
 * when none has it), the filter of the family at its parameters' defaults, and the index of
 * its parameter with a role (RB_ROLE_*; -1 when it has none). */
int rb_family_count(void);
const rb_family_info *rb_family(int family);
const char *rb_family_name(int family);
int rb_family_find(const char *name);
rb_filter rb_family_default(int family);
int rb_family_role(int family, int role);

/* The aliases, and the filter one names (its spec parsed, labelled by the alias; family -1
 * where it could not be made, its table out of memory). */
const rb_alias_info *rb_aliases(int *count);
rb_filter rb_alias_filter(const rb_alias_info *alias);

/* A lattice family's DC-spline (its entry's, or the box spline of its lattice's directions). */
rb_lattice_spline rb_family_spline(int family);

/* The filters that reconstruct on a lattice (RB_LATTICE_*), as text for an error: its
 * families' names and exact. */
void rb_lattice_families(int lattice, char *buf, size_t size);

/* Whether the filter's weights are the device's own texture unit's (weights=texture): its
 * programs read the samples as an image3d_t (rb_reconstruct_texture in kernels/reconstruct.h). */
int rb_filter_texture(const rb_filter *f);

/* Whether its weights are the formulas' own (weights=exact): not the texture unit's, emulated
 * or real, which no shift-invariant filter stands for. */
int rb_filter_weights_exact(const rb_filter *f);

/* Parses a spec (family[:key=value,...] or an alias) into f, with radius and normalisation;
 * its label is the text itself (if shorter than RB_LABEL_MAX). RB_ERR_INPUT with a one-line
 * message naming the bad text. */
int rb_filter_parse(const char *spec, rb_filter *f);

/* The name f was given by (f->label), or where it has none its canonical spec, formatted
 * into buf. */
const char *rb_filter_label(const rb_filter *f, char *buf, size_t size);

/* The two CSV columns every per-filter table starts with, `filter,label`: the canonical spec
 * (the key a reader joins on) and the name it was given by (what tables and plots print). */
void rb_filter_write_columns(FILE *fp, const rb_filter *f);

/* Canonical spec: the family name and every number parameter in table order, choice
 * parameters only when not their default. parse(format(f)) == f. */
void rb_filter_format(const rb_filter *f, char *buf, size_t size);

/* A filter of the family from parameter values, with radius and normalisation (no label). */
rb_filter rb_filter_make(int family, const double *p);

/* The 3D filter h(x, y, z) (sample-spacing units) and its gradient, unit integral. */
double rb_filter_value3(const rb_filter *f, double x, double y, double z, double *grad);

/* The filter the kernels convolve for f: f itself, or a prefiltered family's kernel filter. */
int rb_filter_kernel(const rb_filter *f, rb_filter *kernel);

/* Whether the kernels convolve coefficients other than f's samples: a prefiltered lattice
 * family's (rb_lattice_prefilter), a prefiltered CC family's with poles (not the box's or the
 * tent's, whose samples are their coefficients). */
int rb_filter_prefiltered(const rb_filter *f);

/* The prefilter poles of f into poles (RB_MAX_POLES), their count: 0 but for a prefiltered
 * CC filter of degree 2 or more. */
int rb_filter_poles(const rb_filter *f, double *poles);

/* Floating-point operations to weigh one tap of f {value, with derivative}: of its tap
 * polynomials where it has them (the kernels' form), else its family's tap_operations. */
void rb_filter_tap_operations(const rb_filter *f, double ops[2]);

/* Taps of the filter itself along one axis, ceil(2 radius): the kernels' RB_TAPS. */
long rb_filter_axis_taps(const rb_filter *f);

/* Samples a reconstruction visits: ceil(2r) per axis, cubed (a prefiltered family: those of
 * its kernel filter). */
long rb_filter_taps(const rb_filter *f);

/* Where the normalised profile is not smooth, besides the ends of its support: its family's
 * breaks (the whole numbers, or the family's own), and for a filter normalised by sum the
 * ends of the support shifted by every whole number (the sum's terms start and stop there). */
rb_breaks rb_filter_breaks(const rb_filter *f);

/* The terms of each tap's weight polynomial in the kernels (the family's tap_terms, or the
 * fit's), 0 where the kernels weigh taps by the profile; and whether they are the profile
 * exactly (a piecewise polynomial's) rather than a fit. */
int rb_filter_tap_terms(const rb_filter *f);
int rb_filter_tap_exact(const rb_filter *f);

/* Tap t's weight, t < ceil(2r), at the fraction phi in [0, 1) of a position u (its first tap
 * floor(u - center - radius) + 1, phi that floor's remainder) as the polynomial
 * sum_k a[k * RB_TAP_STRIDE + t] (phi - 1/2)^k, k < rb_filter_tap_terms(f), interpolated from
 * the normalised profile (the one definition) at Chebyshev nodes, the taps from ceil(2r) to
 * RB_TAP_STRIDE 0; then one word: the fraction below which the last tap lies beyond the
 * support and weighs 0 (ceil(2r) - 2r). */
void rb_filter_tap_table(const rb_filter *f, double *a);

/* The filter as kernel argument words (RB_FW_* layout, the family's table, then for a family
 * with tap polynomials their table), their count, and the build options that specialise a
 * program to its family (RB_TAP_POLY and RB_TAP_TABLE: the tap polynomials' terms and where
 * their table starts). */
size_t rb_filter_word_count(const rb_filter *f);
void rb_filter_words(const rb_filter *f, double *words);
void rb_filter_build_options(const rb_filter *f, int fp64, char *buf, size_t size);

/* The build options that make a program one family's: its profile and symmetry, and the
 * precision of real (double with fp64). */
void rb_family_build_options(int family, int fp64, char *buf, size_t size);

/* Prints text in lines of at most 88 columns, each indented by `indent` spaces, the first
 * after `first` (padded to the indent). */
void rb_print_wrapped(FILE *out, const char *first, int indent, const char *text);

/* Prints every family with its parameters, defaults, domains, radius and paper section. */
void rb_filter_list(FILE *out);

#endif
