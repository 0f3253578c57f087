#include "catalogue/pieces.h"

#include "common.h"
#include "catalogue/intern.h"
#include "kernels/rb_shim.h" /* RB_PI */

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TERMS (RB_SPLINE_MAX_DEGREE + 1)
#define MAX_SHIFT 64 /* a cardinal spline keeps the shifts |k| <= K <= MAX_SHIFT ... */
#define TRUNCATION 1e-13 /* ... those whose weight is at least this, relative to the centre's */
#define INVERSE_NODES 4096 /* of the trapezoid rule for the inverse of a sampled kernel */
#define MAX_PIECES (2 * MAX_SHIFT + MAX_TERMS)

/* A piecewise polynomial over the knots lo + j: piece j (0 <= j < pieces) is
 * sum_m c[j][m] t^m in t = x - lo - j on [lo + j, lo + j + 1); zero outside. */
typedef struct {
    double lo;
    int pieces, terms;
    double c[MAX_PIECES][MAX_TERMS];
} spline;

static double binomial(int n, int k)
{
    double b = 1;
    for (int i = 1; i <= k; i++) b = b * (n - k + i) / i;
    return b;
}

/* beta^n from its truncated powers (1/n!) sum_k (-1)^k C(n+1, k) (x + (n+1)/2 - k)_+^n: on
 * piece j the terms k <= j, (t + j - k)^n, expanded in t; whole numbers summed, then divided. */
static void bspline(int n, spline *s)
{
    memset(s, 0, sizeof *s);
    s->lo = -(n + 1) / 2.0;
    s->pieces = s->terms = n + 1;
    double factorial = 1;
    for (int i = 2; i <= n; i++) factorial *= i;
    for (int j = 0; j <= n; j++)
        for (int m = 0; m <= n; m++) {
            double sum = 0;
            for (int k = 0; k <= j; k++)
                sum += (k % 2 ? -1 : 1) * binomial(n + 1, k) * binomial(n, m) * pow(j - k, n - m);
            s->c[j][m] = sum / factorial;
        }
}

/* s += weight times the order-th derivative of src, on the same knots. */
static void add_derivative(spline *s, const spline *src, int order, double weight)
{
    for (int j = 0; j < src->pieces; j++)
        for (int m = 0; m + order < src->terms; m++) {
            double falling = 1;
            for (int i = 1; i <= order; i++) falling *= m + i;
            s->c[j][m] += weight * falling * src->c[j][m + order];
        }
}

static double evaluate(const spline *s, double x)
{
    double at = x - s->lo, j = floor(at), t = at - j, v = 0;
    if (j < 0 || j >= s->pieces) return 0;
    for (int m = s->terms - 1; m >= 0; m--) v = v * t + s->c[(int)j][m];
    return v;
}

/* The cardinal spline of phi, sum_k c_k phi(x - k), c the inverse of the sampled phi:
 * c_k = int_0^1 cos(2 pi k f) / A(f) df with A(f) = sum_m phi(m) cos(2 pi m f) > 0, by the
 * trapezoid rule (for a periodic analytic integrand exact to rounding), the prefilter's
 * impulse response computed independently of its poles. */
static void cardinal(const spline *phi, spline *out)
{
    int reach = phi->pieces / 2 + 1, K = 0;
    double a[MAX_TERMS], c[MAX_SHIFT + 1] = {0};
    for (int m = 0; m <= reach; m++) a[m] = evaluate(phi, m);
    for (int i = 0; i < INVERSE_NODES; i++) {
        double f = (double)i / INVERSE_NODES, A = a[0];
        for (int m = 1; m <= reach; m++) A += 2 * a[m] * cos(2 * RB_PI * m * f);
        for (int k = 0; k <= MAX_SHIFT; k++) c[k] += cos(2 * RB_PI * k * f) / A / INVERSE_NODES;
    }
    for (int k = 1; k <= MAX_SHIFT; k++)
        if (fabs(c[k]) >= TRUNCATION * fabs(c[0])) K = k;
    memset(out, 0, sizeof *out);
    out->lo = phi->lo - K;
    out->pieces = phi->pieces + 2 * K;
    out->terms = phi->terms;
    for (int k = -K; k <= K; k++)
        for (int j = 0; j < phi->pieces; j++)
            for (int m = 0; m < phi->terms; m++) out->c[j + k + K][m] += c[abs(k)] * phi->c[j][m];
}

/* The words of rb_profile_pieces for an even spline: offset, the pieces from the one that
 * holds 0 on, their terms, then their coefficients; interned. */
static size_t table_of(const spline *s, const double **values)
{
    static double words[3 + MAX_PIECES * MAX_TERMS];
    double offset = s->lo - floor(s->lo);
    int first = (int)lround(-offset - s->lo), count = s->pieces - first;
    words[0] = offset, words[1] = count, words[2] = s->terms;
    for (int j = 0; j < count; j++)
        for (int m = 0; m < s->terms; m++) words[3 + j * s->terms + m] = s->c[first + j][m];
    size_t n = 3 + (size_t)count * s->terms;
    *values = rb_table_intern(words, n);
    return n;
}

void rb_pieces_support(const rb_filter *f, double *radius, double *center)
{
    *radius = f->table ? f->table[1] - f->table[0] : NAN;
    *center = 0;
}

void rb_pieces_breaks(const rb_filter *f, rb_breaks *b)
{
    if (!f->table) return;
    *b = rb_breaks_every(1);
    b->at[0] = f->table[0];
    rb_breaks_add(b, -f->table[0]);
}

size_t rb_bspline_table(const double *p, const double **values)
{
    spline plain, made;
    *values = NULL;
    if (!(p[0] >= 0 && p[0] <= RB_SPLINE_MAX_DEGREE)) return 0; /* parsing refuses these */
    bspline((int)p[0], &plain);
    if (p[1] == 0) return table_of(&plain, values);
    cardinal(&plain, &made);
    return table_of(&made, values);
}

/* o-MOMS (Blu, Thevenaz & Unser 2001): beta^n + a2 D^2 beta^n + a4 D^4 beta^n. */
static const struct {
    int n;
    double a2, a4;
    int npoles;
    double poles[2];
} omoms[] = {
    {3, 1.0 / 42, 0, 1, {-0.34413115425505025}}, /* (-13 + sqrt 105) / 8 */
    {5, 1.0 / 33, 1.0 / 7920, 2, {-0.47581271000843991, -0.070925718968685452}},
};

static int omoms_index(const double *p) { return p[0] == 5; }

size_t rb_omoms_table(const double *p, const double **values)
{
    spline beta, plain, made;
    int i = omoms_index(p);
    bspline(omoms[i].n, &beta);
    plain = beta;
    add_derivative(&plain, &beta, 2, omoms[i].a2);
    add_derivative(&plain, &beta, 4, omoms[i].a4);
    if (p[1] == 0) return table_of(&plain, values);
    cardinal(&plain, &made);
    return table_of(&made, values);
}

int rb_omoms_poles(const double *p, double *poles)
{
    int i = omoms_index(p);
    for (int k = 0; k < omoms[i].npoles; k++) poles[k] = omoms[i].poles[k];
    return omoms[i].npoles;
}

/* Poles of the sampled beta^n's inverse, degrees 2..7 (Unser; Thevenaz, Blu & Unser 2000). */
static const double bspline_poles[RB_SPLINE_MAX_DEGREE + 1][3] = {
    [2] = {-0.17157287525380990}, /* sqrt 8 - 3 */
    [3] = {-0.26794919243112270}, /* sqrt 3 - 2 */
    [4] = {-0.36134122590022018, -0.013725429297339121},
    [5] = {-0.43057534709997379, -0.043096288203264653},
    [6] = {-0.48829458930304476, -0.081679271076237513, -0.0014141518083258177},
    [7] = {-0.53528043079643817, -0.12255461519232669, -0.0091486948096082770},
};

int rb_bspline_poles(const double *p, double *poles)
{
    int n = (int)p[0], count = n < 2 ? 0 : n / 2;
    for (int k = 0; k < count; k++) poles[k] = bspline_poles[n][k];
    return count;
}

/* libplacebo's src/filters.c: the piecewise cubics on |x| of 2, 3 and 4 pieces, ascending
 * coefficients in the fraction of |x|. */
static const double spline16[2][4] = {{1, -1.0 / 5, -9.0 / 5, 1}, {0, -7.0 / 15, 4.0 / 5, -1.0 / 3}};
static const double spline36[3][4] = {{1, -3.0 / 209, -453.0 / 209, 13.0 / 11},
                                      {0, -156.0 / 209, 270.0 / 209, -6.0 / 11},
                                      {0, 26.0 / 209, -45.0 / 209, 1.0 / 11}};
static const double spline64[4][4] = {{1, -3.0 / 2911, -6387.0 / 2911, 49.0 / 41},
                                      {0, -2328.0 / 2911, 4032.0 / 2911, -24.0 / 41},
                                      {0, 582.0 / 2911, -1008.0 / 2911, 6.0 / 41},
                                      {0, -97.0 / 2911, 168.0 / 2911, -1.0 / 41}};

size_t rb_panorama_table(const double *p, const double **values)
{
    int pieces = p[0] == 16 ? 2 : p[0] == 36 ? 3 : 4;
    const double *c = pieces == 2 ? spline16[0] : pieces == 3 ? spline36[0] : spline64[0];
    double words[3 + 16] = {0, pieces, 4};
    memcpy(words + 3, c, 4 * pieces * sizeof *c);
    *values = rb_table_intern(words, 3 + 4 * (size_t)pieces);
    return 3 + 4 * (size_t)pieces;
}
