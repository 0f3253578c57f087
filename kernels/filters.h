/* The filter catalogue's formulas (paper §4, SPEC §3): the one definition of every filter,
 * compiled both as the host's double-precision reference and inside the OpenCL kernels.
 *
 * The profiles themselves are in profiles.h (scalar, and in kernels also vector). Host
 * metadata (parameter names, defaults, domains, normalisation) lives in src/filters.c,
 * indexed by the same family ids. */
#ifndef RB_FILTERS_H
#define RB_FILTERS_H

#include "rb_shim.h"

#define RB_SEPARABLE 0
#define RB_SPHERICAL 1

/* X(ID, name, symmetry, profile): adding a family = one line here + its profile + its
 * entry in the host table (src/filters.c). */
#define RB_FAMILIES(X)                                          \
    X(TENT, "tent", RB_SEPARABLE, rb_profile_tent)              \
    X(CUBIC, "cubic", RB_SEPARABLE, rb_profile_cubic)           \
    X(GAUSS, "gauss", RB_SEPARABLE, rb_profile_gauss)           \
    X(COSBELL, "cosbell", RB_SEPARABLE, rb_profile_cosbell)     \
    X(WSINC, "wsinc", RB_SEPARABLE, rb_profile_wsinc)           \
    X(RCOSBELL, "rcosbell", RB_SPHERICAL, rb_profile_cosbell)   \
    X(W3SINC, "w3sinc", RB_SPHERICAL, rb_profile_w3sinc)        \
    X(PASSBAND, "passband", RB_SEPARABLE, rb_profile_passband)  \
    X(CARDINAL, "cubic-prefiltered", RB_SEPARABLE, rb_profile_cardinal)

#define RB_FAMILY_ENUM(id, name, sym, fn) RB_FAMILY_##id,
enum { RB_FAMILIES(RB_FAMILY_ENUM) RB_FAMILY_COUNT };
#undef RB_FAMILY_ENUM

#define RB_MAX_PARAMS 3
/* Largest radius any filter may have: keeps per-axis weight arrays fixed-size on the device. */
#define RB_MAX_RADIUS 7
#define RB_MAX_TAPS (2 * RB_MAX_RADIUS + 2)
/* The cardinal cubic B-spline's profile keeps the terms |k| <= 22 of its infinite sum, whose
 * weights sqrt 3 |z|^|k| (z = sqrt 3 - 2) fall below 1e-12 beyond; radius 24. */
#define RB_CARDINAL_TERMS 22

/* A parsed filter as the formulas see it: family id, support [center - radius, center +
 * radius] (sample spacings; center 0 but for the asymmetric pass-band filters), the constant
 * that gives unit integral over R^3 (per axis for separable filters), the family's parameters
 * in the order of its host table entry, and a table of numbers for a family defined by one
 * (the pass-band designs; NULL otherwise). */
typedef struct {
    int family;
    real radius, center;
    real norm;
    real p[RB_MAX_PARAMS];
    RB_CONSTANT const real *table;
} rb_filter;

/* Entry i (a whole number) of a filter's table, for one abscissa or a row of them. */
RB_PROFILE(real) rb_table_at(RB_CONSTANT const real *table, real i) { return table[(int)i]; }
#ifdef RB_LANES
RB_PROFILE(realv) rb_table_at(RB_CONSTANT const real *table, realv i)
{
    real at[RB_LANES], out[RB_LANES];
    RB_VSTORE(i, 0, at);
    for (int l = 0; l < RB_LANES; l++) out[l] = table[(int)at[l]];
    return RB_VLOAD(0, out);
}
#endif

#define RB_T real
#include "profiles.h"
#undef RB_T
#ifdef RB_LANES
#define RB_T realv
#include "profiles.h"
#undef RB_T
#endif

/* A filter passed to a kernel as words of real: radius, center, norm, the parameters, then
 * the table (if any). */
#define RB_FW_RADIUS 0
#define RB_FW_CENTER 1
#define RB_FW_NORM 2
#define RB_FW_PARAM 3
#define RB_FILTER_WORDS (RB_FW_PARAM + RB_MAX_PARAMS)

#ifdef __OPENCL_C_VERSION__
/* The family is a build-time constant (-DRB_FAMILY=id) so each program folds to one filter. */
#ifndef RB_FAMILY
#define RB_FAMILY 0
#endif
inline rb_filter rb_filter_from_words(__constant real *words)
{
    rb_filter f;
    f.family = RB_FAMILY;
    f.radius = words[RB_FW_RADIUS];
    f.center = words[RB_FW_CENTER];
    f.norm = words[RB_FW_NORM];
    for (int i = 0; i < RB_MAX_PARAMS; i++) f.p[i] = words[RB_FW_PARAM + i];
    f.table = words + RB_FILTER_WORDS;
    return f;
}
#endif

RB_INLINE int rb_family_symmetry(int family)
{
    switch (family) {
#define RB_FAMILY_SYM(id, name, sym, fn) case RB_FAMILY_##id: return sym;
    RB_FAMILIES(RB_FAMILY_SYM)
#undef RB_FAMILY_SYM
    }
    return RB_SEPARABLE;
}

/* The family's unnormalised profile and its derivative. */
RB_INLINE real rb_profile(const rb_filter *f, real x, real *dh)
{
    switch (f->family) {
#define RB_FAMILY_CALL(id, name, sym, fn) case RB_FAMILY_##id: return fn(x, f, dh);
    RB_FAMILIES(RB_FAMILY_CALL)
#undef RB_FAMILY_CALL
    }
    *dh = 0;
    return 0;
}

/* The normalised profile (per-axis weight of a separable filter, radial value of a spherical
 * one) and its derivative. */
RB_INLINE real rb_filter_weight(const rb_filter *f, real x, real *dw)
{
    real dh;
    real h = rb_profile(f, x, &dh);
    *dw = f->norm * dh;
    return f->norm * h;
}

#ifdef RB_LANES
/* The same for a row of RB_LANES abscissae at once (kernels). */
RB_INLINE realv rb_filter_weights(const rb_filter *f, realv x, realv *dw)
{
    realv dh, h = 0;
    switch (f->family) {
#define RB_FAMILY_CALL(id, name, sym, fn) case RB_FAMILY_##id: h = fn(x, f, &dh); break;
    RB_FAMILIES(RB_FAMILY_CALL)
#undef RB_FAMILY_CALL
    default: dh = 0;
    }
    *dw = f->norm * dh;
    return f->norm * h;
}
#endif

#endif
