#include "catalogue/quad.h"

#include <math.h>
#include <stdlib.h>

#define MAX_ORDER 32
#define INTEGRATE_ORDER 20
#define ADAPT_DEPTH 12 /* halvings of a piece at most: 1/4096 of it */

/* Nodes and weights on [-1, 1] by Newton's iteration on the Legendre polynomial. */
static void gauss_legendre(int order, double *x, double *w)
{
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < order; i++) {
        double t = cos(pi * (i + 0.75) / (order + 0.5)), dp = 1;
        for (int iter = 0; iter < 100; iter++) {
            double p0 = 1, p1 = t;
            for (int k = 2; k <= order; k++) {
                double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = order * (t * p1 - p0) / (t * t - 1);
            double step = p1 / dp;
            t -= step;
            if (fabs(step) < 1e-16) break;
        }
        x[i] = t;
        w[i] = 2 / ((1 - t * t) * dp * dp);
    }
}

rb_breaks rb_breaks_every(double period) { return (rb_breaks){period, 1, {0}}; }

rb_breaks rb_breaks_finer(rb_breaks b, double most)
{
    b.period /= ceil(b.period / most - 1e-12);
    return b;
}

double rb_breaks_distance(const rb_breaks *b, double x)
{
    double d = INFINITY;
    for (int i = 0; i < b->count; i++) {
        double u = (x - b->at[i]) / b->period;
        d = fmin(d, fabs(u - round(u)) * b->period);
    }
    return d;
}

int rb_breaks_add(rb_breaks *b, double x)
{
    if (rb_breaks_distance(b, x) <= 1e-12 * b->period) return 0;
    if (b->count == RB_BREAK_PHASES) return -1;
    b->at[b->count++] = x;
    return 1;
}

/* The end of the piece that starts at lo: the first break beyond it (a break within rounding
 * of lo is lo's own), or b. */
static double piece_end(double lo, double b, const rb_breaks *breaks)
{
    double hi = b;
    for (int i = 0; i < breaks->count; i++) {
        double a = breaks->at[i], k = floor((lo - a) / breaks->period + 1e-12) + 1;
        hi = fmin(hi, a + k * breaks->period);
    }
    return hi;
}

/* The order-point rule (gx, gw on [-1, 1]) mapped onto [lo, hi]. */
static void map_piece(double lo, double hi, int order, const double *gx, const double *gw,
                      double *x, double *w)
{
    double mid = (lo + hi) / 2, half = (hi - lo) / 2;
    for (int i = 0; i < order; i++) {
        x[i] = mid + half * gx[i];
        w[i] = half * gw[i];
    }
}

int rb_quad_nodes(double a, double b, const rb_breaks *breaks, int order, double *x, double *w)
{
    double gx[MAX_ORDER], gw[MAX_ORDER];
    int n = 0;
    gauss_legendre(order, gx, gw);
    for (double lo = a, hi; lo < b; lo = hi, n += order) {
        hi = piece_end(lo, b, breaks);
        map_piece(lo, hi, order, gx, gw, x + n, w + n);
    }
    return n;
}

double rb_integrate(rb_integrand f, const void *ctx, double a, double b, const rb_breaks *breaks)
{
    double gx[INTEGRATE_ORDER], gw[INTEGRATE_ORDER], x[INTEGRATE_ORDER], w[INTEGRATE_ORDER];
    double sum = 0;
    gauss_legendre(INTEGRATE_ORDER, gx, gw);
    for (double lo = a, hi; lo < b; lo = hi) {
        hi = piece_end(lo, b, breaks);
        map_piece(lo, hi, INTEGRATE_ORDER, gx, gw, x, w);
        for (int i = 0; i < INTEGRATE_ORDER; i++) sum += w[i] * f(x[i], ctx);
    }
    return sum;
}

/* The adaptive node set being made: the rule on [-1, 1], the integrand, the tolerance per
 * unit length, and the nodes so far (grown by doubling). */
typedef struct {
    int order;
    const double *gx, *gw;
    rb_integrand f;
    const void *ctx;
    double density;
    double *x, *w;
    int n, cap;
} adaptive;

/* The rule on [lo, hi]; *mass: its sum of |terms|, the scale of its rounding. */
static double rule_on(const adaptive *ad, double lo, double hi, double *mass)
{
    double mid = (lo + hi) / 2, half = (hi - lo) / 2, sum = 0;
    *mass = 0;
    for (int i = 0; i < ad->order; i++) {
        double v = ad->gw[i] * ad->f(mid + half * ad->gx[i], ad->ctx);
        sum += v, *mass += fabs(v);
    }
    *mass *= half;
    return sum * half;
}

static int append_piece(adaptive *ad, double lo, double hi)
{
    if (ad->n + ad->order > ad->cap) {
        int cap = 2 * ad->cap > ad->n + ad->order ? 2 * ad->cap : ad->n + ad->order + 256;
        double *x = realloc(ad->x, cap * sizeof(double)), *w = x ? realloc(ad->w, cap * sizeof(double)) : NULL;
        if (x) ad->x = x;
        if (!x || !w) return -1;
        ad->w = w, ad->cap = cap;
    }
    map_piece(lo, hi, ad->order, ad->gx, ad->gw, ad->x + ad->n, ad->w + ad->n);
    ad->n += ad->order;
    return 0;
}

/* [lo, hi], where the rule gives `whole`: kept when its halves agree (within the density, or
 * within the rounding of the terms: 1e-14 of their magnitudes, some 50 roundings), else each
 * half in turn. */
static int adapt(adaptive *ad, double lo, double hi, double whole, int depth)
{
    double mid = (lo + hi) / 2, left_mass, right_mass;
    double left = rule_on(ad, lo, mid, &left_mass), right = rule_on(ad, mid, hi, &right_mass);
    double tol = ad->density * (hi - lo) + 1e-14 * (left_mass + right_mass);
    if (depth == 0 || fabs(left + right - whole) <= tol) return append_piece(ad, lo, hi);
    return adapt(ad, lo, mid, left, depth - 1) || adapt(ad, mid, hi, right, depth - 1);
}

int rb_quad_adaptive_nodes(double a, double b, const rb_breaks *breaks, int order, rb_integrand f,
                           const void *ctx, double density, double **x, double **w)
{
    double gx[MAX_ORDER], gw[MAX_ORDER], mass;
    gauss_legendre(order, gx, gw);
    adaptive ad = {order, gx, gw, f, ctx, density, NULL, NULL, 0, 0};
    int st = 0;
    for (double lo = a, hi; lo < b && !st; lo = hi) {
        hi = piece_end(lo, b, breaks);
        st = adapt(&ad, lo, hi, rule_on(&ad, lo, hi, &mass), ADAPT_DEPTH);
    }
    *x = ad.x, *w = ad.w;
    return st ? -1 : ad.n;
}
