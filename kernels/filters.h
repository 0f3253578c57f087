/* The filter catalogue's formulas (paper §4, SPEC §3): the one definition of every filter,
 * compiled both as the host's double-precision reference and inside the OpenCL kernels.
 *
 * Each profile returns the unnormalised 1D profile h_s(x) of a separable filter, or the
 * radial profile h_r(r), r >= 0, of a spherical one, and stores its derivative in *dh.
 * Profiles are zero at and beyond their radius. Host metadata (parameter names, defaults,
 * domains, normalisation) lives in src/filters.c, indexed by the same family ids. */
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
    X(W3SINC, "w3sinc", RB_SPHERICAL, rb_profile_w3sinc)

#define RB_FAMILY_ENUM(id, name, sym, fn) RB_FAMILY_##id,
enum { RB_FAMILIES(RB_FAMILY_ENUM) RB_FAMILY_COUNT };
#undef RB_FAMILY_ENUM

#define RB_MAX_PARAMS 3
/* Largest radius any filter may have: keeps per-axis weight arrays fixed-size on the device. */
#define RB_MAX_RADIUS 7
#define RB_MAX_TAPS (2 * RB_MAX_RADIUS + 2)

/* A parsed filter as the formulas see it: family id, support radius (sample spacings),
 * the constant that gives unit integral over R^3 (per axis for separable filters), and the
 * family's parameters in the order of its host table entry. */
typedef struct {
    int family;
    real radius;
    real norm;
    real p[RB_MAX_PARAMS];
} rb_filter;

/* Trilinear (§4.1): (1 - |x|) on |x| < 1. Unit integral already. */
RB_INLINE real rb_profile_tent(real x, const real *p, real *dh)
{
    (void)p;
    real a = fabs(x);
    if (a >= 1) { *dh = 0; return 0; }
    *dh = x > 0 ? -1 : (x < 0 ? 1 : 0);
    return 1 - a;
}

/* Mitchell–Netravali cubic (§4.1), p = {B, C}; the 1/6 applies to both pieces (SPEC §3),
 * which is the only reading that is continuous and of unit integral. */
RB_INLINE real rb_profile_cubic(real x, const real *p, real *dh)
{
    real B = p[0], C = p[1], a = fabs(x), s = x < 0 ? -1 : 1;
    real c3, c2, c1, c0;
    if (a < 1) {
        c3 = 12 - 9 * B - 6 * C; c2 = -18 + 12 * B + 6 * C; c1 = 0; c0 = 6 - 2 * B;
    } else if (a < 2) {
        c3 = -B - 6 * C; c2 = 6 * B + 30 * C; c1 = -12 * B - 48 * C; c0 = 8 * B + 24 * C;
    } else {
        *dh = 0; return 0;
    }
    *dh = s * ((3 * c3 * a + 2 * c2) * a + c1) / 6;
    return (((c3 * a + c2) * a + c1) * a + c0) / 6;
}

/* Truncated Gaussian (§4.1), p = {sigma, x_m}. */
RB_INLINE real rb_profile_gauss(real x, const real *p, real *dh)
{
    real sigma = p[0], xm = p[1];
    if (fabs(x) >= xm) { *dh = 0; return 0; }
    real g = exp(-x * x / (2 * sigma * sigma));
    *dh = -x / (sigma * sigma) * g;
    return g;
}

/* Cosine bell (§4.1), p = {x_m}: 1 + cos(pi x / x_m). Also the radial profile of the rotated
 * cosine bell (§4.2). */
RB_INLINE real rb_profile_cosbell(real x, const real *p, real *dh)
{
    real xm = p[0];
    if (fabs(x) >= xm) { *dh = 0; return 0; }
    real k = (real)RB_PI / xm;
    *dh = -k * sin(k * x);
    return 1 + cos(k * x);
}

/* sin(u)/u and its derivative; the series (truncated after u^8) near 0, where the quotient
 * cancels. */
RB_INLINE real rb_sinc_u(real u, real *d)
{
    if (fabs(u) < (real)RB_SERIES_LIMIT) {
        real u2 = u * u;
        *d = u * (-(real)1 / 3 + u2 * ((real)1 / 30 - u2 * ((real)1 / 840 - u2 / 45360)));
        return 1 - u2 / 6 * (1 - u2 / 20 * (1 - u2 / 42 * (1 - u2 / 72)));
    }
    real s = sin(u), c = cos(u);
    *d = (u * c - s) / (u * u);
    return s / u;
}

/* Cosine-windowed sinc (§4.1), p = {x_m}: (1 + cos(pi x/x_m)) sinc(4x/x_m), literally as
 * printed (two sinc cycles inside the window; interpolating only at x_m = 4). */
RB_INLINE real rb_profile_wsinc(real x, const real *p, real *dh)
{
    if (fabs(x) >= p[0]) { *dh = 0; return 0; }
    real dw, ds;
    real w = rb_profile_cosbell(x, p, &dw);
    real k = 4 * (real)RB_PI / p[0];
    real s = rb_sinc_u(k * x, &ds);
    *dh = dw * s + w * ds * k;
    return w * s;
}

/* j(t) = 3 (sin t - t cos t) / t^3, the 3-sinc (inverse transform of a ball), j(0) = 1;
 * the series (truncated after t^8) near 0, where the difference cancels. */
RB_INLINE real rb_sinc3(real t, real *d)
{
    if (t < (real)RB_SERIES_LIMIT) {
        real t2 = t * t;
        *d = t * (-(real)1 / 5 + t2 * ((real)1 / 70 - t2 * ((real)1 / 2520 - t2 / 166320)));
        return 1 - t2 / 10 * (1 - t2 / 28 * (1 - t2 / 54 * (1 - t2 / 88)));
    }
    real s = sin(t), c = cos(t), t2 = t * t;
    real j = 3 * (s - t * c) / (t2 * t);
    *d = 3 * s / t2 - 3 * j / t;
    return j;
}

/* Windowed 3-sinc (§4.2, SPEC §3.1), p = {r_m, form}. form 0: (1 + cos(pi r/r_m)) j(4 pi r/r_m),
 * the spherical analogue of wsinc (band edge f_N at r_m = 4). form 1: the printed
 * (1 + cos(pi a)) (sin a - a cos a)/a^3, a = r/r_m, which is j(a)/3 up to the normalisation. */
RB_INLINE real rb_profile_w3sinc(real r, const real *p, real *dh)
{
    if (r >= p[0]) { *dh = 0; return 0; }
    real dw, dj;
    real w = rb_profile_cosbell(r, p, &dw);
    real k = (p[1] != 0 ? 1 : 4 * (real)RB_PI) / p[0];
    real j = rb_sinc3(k * r, &dj);
    *dh = dw * j + w * dj * k;
    return w * j;
}

/* A filter passed to a kernel as words of real: radius, norm, then the parameters. */
#define RB_FW_RADIUS 0
#define RB_FW_NORM 1
#define RB_FW_PARAM 2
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
    f.norm = words[RB_FW_NORM];
    for (int i = 0; i < RB_MAX_PARAMS; i++) f.p[i] = words[RB_FW_PARAM + i];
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
#define RB_FAMILY_CALL(id, name, sym, fn) case RB_FAMILY_##id: return fn(x, f->p, dh);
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

#endif
