/* Gauss–Legendre quadrature on panels: node sets for the kernels, integrals on the host. */
#ifndef RB_QUAD_H
#define RB_QUAD_H

typedef double (*rb_integrand)(double x, const void *ctx);

/* Break points (where an integrand is not smooth: a piecewise profile's knots): every
 * at[i] + k period, k whole, i < count. The panels of a quadrature end at each of them
 * inside [a, b] and at a and b. */
#define RB_BREAK_PHASES 3
typedef struct {
    double period;
    int count;
    double at[RB_BREAK_PHASES];
} rb_breaks;

/* Breaks at every multiple of period. */
rb_breaks rb_breaks_every(double period);

/* The same breaks on a period cut in the fewest whole parts that make it at most `most`
 * (finer panels, every break kept). */
rb_breaks rb_breaks_finer(rb_breaks b, double most);

/* Adds breaks at x + k period: 1 when added, 0 where they are there already, -1 where count
 * is full (RB_BREAK_PHASES: enough for the catalogue, rb_filter_breaks). */
int rb_breaks_add(rb_breaks *b, double x);

/* Distance from x to its nearest break. */
double rb_breaks_distance(const rb_breaks *b, double x);

/* Pieces of [a, b] between its breaks: how many, so callers can size node arrays as
 * pieces * order. */
int rb_quad_pieces(double a, double b, const rb_breaks *breaks);

/* Nodes and weights of `order`-point Gauss–Legendre on each piece of [a, b]; returns the count
 * (rb_quad_pieces * order, order <= 32). */
int rb_quad_nodes(double a, double b, const rb_breaks *breaks, int order, double *x, double *w);

/* Integral of f over [a, b] by 20-point Gauss–Legendre on each piece. */
double rb_integrate(rb_integrand f, const void *ctx, double a, double b, const rb_breaks *breaks);

#endif
