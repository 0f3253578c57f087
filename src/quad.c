#include "quad.h"

#include <math.h>

#define GL_ORDER 20

/* Nodes and weights on [-1, 1] by Newton's iteration on the Legendre polynomial. */
static void gauss_legendre(double *x, double *w)
{
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < GL_ORDER; i++) {
        double t = cos(pi * (i + 0.75) / (GL_ORDER + 0.5)), dp = 1;
        for (int iter = 0; iter < 100; iter++) {
            double p0 = 1, p1 = t;
            for (int k = 2; k <= GL_ORDER; k++) {
                double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = GL_ORDER * (t * p1 - p0) / (t * t - 1);
            double step = p1 / dp;
            t -= step;
            if (fabs(step) < 1e-16) break;
        }
        x[i] = t;
        w[i] = 2 / ((1 - t * t) * dp * dp);
    }
}

static double integrate_piece(rb_integrand f, const void *ctx, double a, double b,
                              const double *x, const double *w)
{
    double mid = (a + b) / 2, half = (b - a) / 2, sum = 0;
    for (int i = 0; i < GL_ORDER; i++) sum += w[i] * f(mid + half * x[i], ctx);
    return sum * half;
}

double rb_integrate(rb_integrand f, const void *ctx, double a, double b, double panel)
{
    double x[GL_ORDER], w[GL_ORDER];
    gauss_legendre(x, w);
    double sum = 0, lo = a;
    while (lo < b) {
        double hi = (floor(lo / panel + 1e-12) + 1) * panel;
        if (hi > b) hi = b;
        sum += integrate_piece(f, ctx, lo, hi, x, w);
        lo = hi;
    }
    return sum;
}
