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

/* Nodes and weights of `order`-point Gauss–Legendre on each piece of [a, b] between its
 * breaks (order <= 32; the arrays hold order times the pieces); returns the count. */
int rb_quad_nodes(double a, double b, const rb_breaks *breaks, int order, double *x, double *w);

/* The same nodes, each piece halved (up to 12 times) until the rule integrates f on it within
 * density * its width of what it gives on its two halves: for what no break can say, where f
 * is narrower than a piece (a steep window) or bends between the breaks. *x and *w are
 * malloc'd (also on failure: free them); returns the count, -1 out of memory. */
int rb_quad_adaptive_nodes(double a, double b, const rb_breaks *breaks, int order, rb_integrand f,
                           const void *ctx, double density, double **x, double **w);

/* Integral of f over [a, b] by 20-point Gauss–Legendre on each piece. */
double rb_integrate(rb_integrand f, const void *ctx, double a, double b, const rb_breaks *breaks);

#endif
