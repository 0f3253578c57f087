#include "catalogue/boxspline.h"

#include <math.h>
#include <string.h>

static double det3(const double a[3], const double b[3], const double c[3])
{
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/* x = t0 a + t1 b + t2 c by Cramer's rule; 0 where the three do not span. */
static int solve3(const double a[3], const double b[3], const double c[3], const double x[3],
                  double t[3])
{
    double d = det3(a, b, c);
    if (fabs(d) < 1e-300) return 0;
    t[0] = det3(x, b, c) / d;
    t[1] = det3(a, x, c) / d;
    t[2] = det3(a, b, x) / d;
    return 1;
}

int rb_box_spans(const rb_box *b)
{
    for (int i = 0; i < b->n; i++)
        for (int j = i + 1; j < b->n; j++)
            for (int k = j + 1; k < b->n; k++)
                if (fabs(det3(b->xi[i], b->xi[j], b->xi[k])) > 1e-12) return 1;
    return 0;
}

/* b without column j. */
static rb_box without(const rb_box *b, int j)
{
    rb_box r = {0, {{0}}};
    for (int i = 0; i < b->n; i++)
        if (i != j) memcpy(r.xi[r.n++], b->xi[i], sizeof r.xi[0]);
    return r;
}

/* Some t with Xi t = x: the least-norm one, t = Xi^T (Xi Xi^T)^-1 x. */
static void coefficients(const rb_box *b, const double x[3], double *t)
{
    double g[3][3] = {{0}}, y[3];
    for (int i = 0; i < b->n; i++)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) g[r][c] += b->xi[i][r] * b->xi[i][c];
    solve3(g[0], g[1], g[2], x, y); /* g is symmetric: its columns are its rows */
    for (int i = 0; i < b->n; i++)
        t[i] = b->xi[i][0] * y[0] + b->xi[i][1] * y[1] + b->xi[i][2] * y[2];
}

/* Whether x lies outside the box bounding the support Xi [0, 1]^n. */
static int outside(const rb_box *b, const double x[3])
{
    for (int a = 0; a < 3; a++) {
        double lo = 0, hi = 0;
        for (int i = 0; i < b->n; i++) b->xi[i][a] < 0 ? (lo += b->xi[i][a]) : (hi += b->xi[i][a]);
        if (x[a] < lo - 1e-12 || x[a] > hi + 1e-12) return 1;
    }
    return 0;
}

/* Points on a face of a parallelepiped (within FACE of it, in its coefficients) count as inside
 * where a step from them toward this direction (none of the directions' planes contain it)
 * enters: so every parallelepiped takes the same side, and the recurrence gives the spline's
 * limit from that side, its value where it is continuous (a half-open [0, 1)^3 would give the
 * linear BCC box spline 0 at its own centre, where its value is its largest). */
#define FACE 1e-12
static const double toward[3] = {0.5772156649, 0.2718281828, 0.1414213562};

/* The uncentred M_Xi(x): for three columns 1/|det| on the parallelepiped Xi [0, 1]^3 (its faces
 * by `toward`); above, (n - 3) M_Xi(x) = sum_j t_j M_{Xi\j}(x) + (1 - t_j) M_{Xi\j}(x - xi_j) for
 * any t with Xi t = x, over the j whose removal leaves a spanning set (de Boor's recurrence). */
static double uncentred(const rb_box *b, const double x[3])
{
    if (outside(b, x)) return 0;
    if (b->n == 3) {
        double t[3], tv[3];
        if (!solve3(b->xi[0], b->xi[1], b->xi[2], x, t)) return 0;
        solve3(b->xi[0], b->xi[1], b->xi[2], toward, tv);
        for (int a = 0; a < 3; a++) { /* on a face: inside if moving toward `toward` enters */
            int at0 = fabs(t[a]) < FACE, at1 = fabs(t[a] - 1) < FACE;
            if (at0 ? tv[a] < 0 : at1 ? tv[a] > 0 : !(t[a] > 0 && t[a] < 1)) return 0;
        }
        return 1 / fabs(det3(b->xi[0], b->xi[1], b->xi[2]));
    }
    double t[RB_BOX_MAX_DIRECTIONS], sum = 0;
    coefficients(b, x, t);
    for (int j = 0; j < b->n; j++) {
        rb_box rest = without(b, j);
        if (!rb_box_spans(&rest)) continue;
        double shifted[3] = {x[0] - b->xi[j][0], x[1] - b->xi[j][1], x[2] - b->xi[j][2]};
        sum += t[j] * uncentred(&rest, x) + (1 - t[j]) * uncentred(&rest, shifted);
    }
    return sum / (b->n - 3);
}

/* Whether column j is independent of the `got` columns picked. */
static int independent(const rb_box *b, const int *pick, int got, int j)
{
    const double *u = b->xi[j], *p = b->xi[pick[0]];
    if (got == 0) return fabs(u[0]) + fabs(u[1]) + fabs(u[2]) > 0;
    if (got == 2) return fabs(det3(p, b->xi[pick[1]], u)) > 1e-12;
    double c[3] = {p[1] * u[2] - p[2] * u[1], p[2] * u[0] - p[0] * u[2], p[0] * u[1] - p[1] * u[0]};
    return fabs(c[0]) + fabs(c[1]) + fabs(c[2]) > 1e-12;
}

/* The gradient from the derivatives along three independent columns whose removal leaves a
 * spanning set: D_xi M(x) = M_{Xi\xi}(x) - M_{Xi\xi}(x - xi), then grad . xi = D_xi solved. */
static void gradient(const rb_box *b, const double x[3], double grad[3])
{
    int pick[3] = {0, 0, 0}, got = 0;
    for (int j = 0; j < b->n && got < 3; j++) {
        rb_box rest = without(b, j);
        if (rb_box_spans(&rest) && independent(b, pick, got, j)) pick[got++] = j;
    }
    double d[3], col[3][3]; /* col[a][k]: component a of direction k */
    for (int k = 0; k < 3; k++) {
        const double *xi = b->xi[pick[k]];
        rb_box rest = without(b, pick[k]);
        double shifted[3] = {x[0] - xi[0], x[1] - xi[1], x[2] - xi[2]};
        d[k] = uncentred(&rest, x) - uncentred(&rest, shifted);
        for (int a = 0; a < 3; a++) col[a][k] = xi[a];
    }
    solve3(col[0], col[1], col[2], d, grad); /* sum_a grad_a xi_k[a] = d_k */
}

double rb_box_value(const rb_box *b, const double x[3], double grad[3])
{
    double u[3] = {x[0], x[1], x[2]};
    for (int i = 0; i < b->n; i++)
        for (int a = 0; a < 3; a++) u[a] += b->xi[i][a] / 2;
    if (grad) gradient(b, u, grad);
    return uncentred(b, u);
}
