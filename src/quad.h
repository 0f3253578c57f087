/* Gauss–Legendre quadrature on panels, for the host's normalisation constants. */
#ifndef RB_QUAD_H
#define RB_QUAD_H

typedef double (*rb_integrand)(double x, const void *ctx);

/* Integral of f over [a, b], split at every multiple of `panel` (break points of piecewise
 * filters sit there) and integrated with 20-point Gauss–Legendre on each piece. */
double rb_integrate(rb_integrand f, const void *ctx, double a, double b, double panel);

#endif
