/* Gauss–Legendre quadrature on panels: node sets for the kernels, integrals on the host. */
#ifndef RB_QUAD_H
#define RB_QUAD_H

typedef double (*rb_integrand)(double x, const void *ctx);

/* Pieces of [a, b] split at every multiple of `panel` (break points of the piecewise filters
 * sit there): how many, so callers can size node arrays as pieces * order. */
int rb_quad_pieces(double a, double b, double panel);

/* Nodes and weights of `order`-point Gauss–Legendre on each piece of [a, b]; returns the count
 * (rb_quad_pieces * order, order <= 32). */
int rb_quad_nodes(double a, double b, double panel, int order, double *x, double *w);

/* Integral of f over [a, b] by 20-point Gauss–Legendre on each piece. */
double rb_integrate(rb_integrand f, const void *ctx, double a, double b, double panel);

#endif
