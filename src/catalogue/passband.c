#include "catalogue/passband.h"

#include "common.h"
#include "kernels/rb_shim.h" /* RB_PI */

#include <glpk.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static double grid_frequency(double fm, int i, int count) { return fm * i / (count - 1); }
static double direction(int d) { return 2 * RB_PI * d / RB_PASSBAND_DIRECTIONS; }

/* The complex error sum_k w_k e^{i 2 pi f k} - e^{i 2 pi f delta}. */
static void error_at(int taps, const double *w, double f, double delta, double *re, double *im)
{
    int m = taps / 2;
    *re = -cos(2 * RB_PI * f * delta), *im = -sin(2 * RB_PI * f * delta);
    for (int k = -m; k <= m; k++) {
        *re += w[k + m] * cos(2 * RB_PI * f * k);
        *im += w[k + m] * sin(2 * RB_PI * f * k);
    }
}

double rb_passband_lp_error(int taps, const double *w, double fm, double delta)
{
    double worst = -INFINITY;
    for (int i = 0; i < RB_PASSBAND_GRID; i++) {
        double re, im;
        error_at(taps, w, grid_frequency(fm, i, RB_PASSBAND_GRID), delta, &re, &im);
        for (int d = 0; d < RB_PASSBAND_DIRECTIONS; d++)
            worst = fmax(worst, re * cos(direction(d)) + im * sin(direction(d)));
    }
    return worst;
}

double rb_passband_true_error(int taps, const double *w, double fm, double delta)
{
    double worst = 0;
    for (int i = 0; i < RB_PASSBAND_CHECK_GRID; i++) {
        double re, im;
        error_at(taps, w, grid_frequency(fm, i, RB_PASSBAND_CHECK_GRID), delta, &re, &im);
        worst = fmax(worst, hypot(re, im));
    }
    return worst;
}

/* Stage 1, the minimax error: min t over (w, t >= 0) subject to, for every grid frequency
 * f_i and angle theta, Re((H(f_i) - e^{i 2 pi f_i delta}) e^{-i theta}) <= t, i.e.
 * sum_k w_k cos(2 pi f_i k - theta) - t <= cos(2 pi f_i delta - theta): a linear program for
 * GLPK. Only the right-hand sides depend on delta. `reversed` builds the rows in the opposite
 * order (for the test that the design does not depend on it). */
typedef struct {
    glp_prob *lp;
    int taps, reversed;
    double fm;
} minimax_lp;

#define ROWS (RB_PASSBAND_GRID * RB_PASSBAND_DIRECTIONS)

/* Row r (0-based, frequency-major) of the constraints: its coefficients c[0..taps) and,
 * without the error bound, its right-hand side. */
static void constraint(int taps, double fm, int r, double delta, double *c, double *rhs)
{
    int m = taps / 2, i = r / RB_PASSBAND_DIRECTIONS, dir = r % RB_PASSBAND_DIRECTIONS;
    double f = grid_frequency(fm, i, RB_PASSBAND_GRID);
    for (int k = -m; c && k <= m; k++) c[k + m] = cos(2 * RB_PI * f * k - direction(dir));
    *rhs = cos(2 * RB_PI * f * delta - direction(dir));
}

static int glpk_row(const minimax_lp *d, int r) { return 1 + (d->reversed ? ROWS - 1 - r : r); }

static minimax_lp build_lp(int taps, double fm, int reversed)
{
    minimax_lp d = {glp_create_prob(), taps, reversed, fm};
    int ind[RB_PASSBAND_MAX_TAPS + 2]; /* GLPK counts from 1: taps, then t */
    double val[RB_PASSBAND_MAX_TAPS + 2], rhs;
    glp_set_obj_dir(d.lp, GLP_MIN);
    glp_add_cols(d.lp, taps + 1);
    for (int c = 1; c <= taps; c++) glp_set_col_bnds(d.lp, c, GLP_FR, 0, 0);
    glp_set_col_bnds(d.lp, taps + 1, GLP_LO, 0, 0);
    glp_set_obj_coef(d.lp, taps + 1, 1);
    glp_add_rows(d.lp, ROWS);
    for (int r = 0; r < ROWS; r++) {
        constraint(taps, fm, r, 0, val + 1, &rhs);
        for (int k = 1; k <= taps + 1; k++) ind[k] = k;
        val[taps + 1] = -1;
        glp_set_mat_row(d.lp, glpk_row(&d, r), taps + 1, ind, val);
    }
    return d;
}

/* Solves for the offset by the dual simplex, from the previous optimal basis (new right-hand
 * sides keep it dual feasible) or, the first time, from GLPK's initial one (the taps free at 0
 * and t at its bound 0 with cost 1: dual feasible too) — many times faster than the primal. */
static int solve_minimax(const minimax_lp *d, double delta, double *w, double *t)
{
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.meth = GLP_DUALP;
    parm.tol_bnd = 1e-10;
    parm.tol_dj = 1e-10;
    for (int r = 0; r < ROWS; r++) {
        double rhs;
        constraint(d->taps, d->fm, r, delta, NULL, &rhs);
        glp_set_row_bnds(d->lp, glpk_row(d, r), GLP_UP, 0, rhs);
    }
    int ret = glp_simplex(d->lp, &parm);
    if (ret != 0 || glp_get_status(d->lp) != GLP_OPT) {
        rb_error("GLPK found no optimum for passband:n=%d,fm=%g at offset %g (glp_simplex %d, "
                 "status %d)", d->taps, d->fm, delta, ret, glp_get_status(d->lp));
        return RB_ERR_RUNTIME;
    }
    for (int k = 0; k < d->taps; k++) w[k] = glp_get_col_prim(d->lp, k + 1);
    *t = glp_get_obj_val(d->lp);
    return RB_OK;
}

static double dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int k = 0; k < n; k++) s += a[k] * b[k];
    return s;
}

/* The stage-2 solver's vectors: taps and one more (an error bound), the most columns too. */
#define VEC (RB_PASSBAND_MAX_TAPS + 1)

/* Modified Gram-Schmidt, in place: the count columns q[j][0..len) become orthonormal, R's upper
 * triangle goes to r[i][j]. 0 when a column's remainder is at most relative times its length
 * plus absolute (numerically in the span of those before it). */
static int gram_schmidt(int len, int count, double q[][VEC], double r[][VEC], double relative,
                        double absolute)
{
    for (int j = 0; j < count; j++) {
        double before = sqrt(dot(len, q[j], q[j]));
        for (int i = 0; i < j; i++) {
            r[i][j] = dot(len, q[i], q[j]);
            for (int k = 0; k < len; k++) q[j][k] -= r[i][j] * q[i][k];
        }
        r[j][j] = sqrt(dot(len, q[j], q[j]));
        if (r[j][j] <= relative * before + absolute) return 0;
        for (int k = 0; k < len; k++) q[j][k] /= r[j][j];
    }
    return 1;
}

/* Least squares min |A z - f| over z, A's cols columns (of rows numbers, cols <= rows) in q
 * (overwritten); 0 when a column is all but 1e-12 of it in the others' span. Neighbouring
 * constraints of a design with a small error are nearly that parallel and the answer needs
 * them (at 1e-9, n = 5, f_m = 0.1 lost 10 of its 65 offsets' answers); 1e-12 is still 10^4
 * times the rounding of a truly dependent column, and least_norm checks its answer against
 * the rows themselves. */
static int least_squares(int rows, int cols, double q[][VEC], const double *f, double *z)
{
    double r[VEC][VEC] = {{0}};
    if (!gram_schmidt(rows, cols, q, r, 1e-12, 0)) return 0;
    for (int j = cols - 1; j >= 0; j--) { /* R z = Q^T f */
        z[j] = dot(rows, q[j], f);
        for (int i = j + 1; i < cols; i++) z[j] -= r[j][i] * z[i];
        z[j] /= r[j][j];
    }
    return 1;
}

/* The least-norm x with c_r x = d_r for the rows r in set, e[r] holding (-c_r, -d_r): x = Q z
 * with Q R the Gram-Schmidt factors of the rows' c_r (as columns) and R^T z = d. 0 when the
 * rows are dependent. */
static int least_norm_on(int taps, int count, const int *set, double (*e)[VEC], double *x)
{
    double q[VEC][VEC], r[VEC][VEC] = {{0}}, z[VEC];
    if (count > taps) return 0;
    for (int j = 0; j < count; j++)
        for (int k = 0; k < taps; k++) q[j][k] = -e[set[j]][k];
    if (!gram_schmidt(taps, count, q, r, 0, 1e-12)) return 0;
    for (int j = 0; j < count; j++) { /* R^T z = d */
        z[j] = -e[set[j]][taps];
        for (int i = 0; i < j; i++) z[j] -= r[i][j] * z[i];
        z[j] /= r[j][j];
    }
    for (int k = 0; k < taps; k++) {
        x[k] = 0;
        for (int j = 0; j < count; j++) x[k] += q[j][k] * z[j];
    }
    return 1;
}

/* Stage 2, one design among the minimax ones (their set is often a whole face, and which
 * vertex the simplex stops at depends on pivoting): the taps of least norm sum_k w_k^2 (the
 * filter's white-noise gain) whose linearised error stays within `bound` everywhere, c_r w <=
 * d_r for every row r: the projection of 0 onto that polytope, which is unique. Solved as
 * least-distance programming through non-negative least squares (Lawson & Hanson, "Solving
 * Least Squares Problems", ch. 23): u >= 0 minimising |E u - e|, E's column r (-c_r, -d_r),
 * e = (0, .., 0, 1); then w = -(E u - e)_k / (E u - e)_taps. */
static int least_norm(int taps, double fm, double delta, double bound, double *w)
{
    static double e[ROWS][VEC], u[ROWS];
    static unsigned char passive[ROWS];
    int rows = taps + 1, set[VEC], n_set = 0;
    double f[VEC] = {0}, res[VEC];
    f[taps] = 1;
    for (int r = 0; r < ROWS; r++) {
        double rhs;
        constraint(taps, fm, r, delta, e[r], &rhs);
        for (int k = 0; k < taps; k++) e[r][k] = -e[r][k];
        e[r][taps] = -(rhs + bound);
        u[r] = 0, passive[r] = 0;
    }
    for (int outer = 0; outer < 20 * VEC; outer++) {
        for (int k = 0; k < rows; k++) res[k] = f[k]; /* f - E u */
        for (int a = 0; a < n_set; a++)
            for (int k = 0; k < rows; k++) res[k] -= e[set[a]][k] * u[set[a]];
        int best = -1;
        double most = 1e-12;
        for (int r = 0; r < ROWS; r++) {
            if (passive[r]) continue;
            double g = 0;
            for (int k = 0; k < rows; k++) g += e[r][k] * res[k];
            if (g > most) most = g, best = r;
        }
        if (best < 0) { /* optimal: the residual E u - f gives the taps */
            /* the passive columns are the constraints the answer meets as equalities: the
             * least-norm taps on them, c_r x = d_r, taken from the rows themselves (the
             * residual's own rounding leaves them 1e-9 out); rounding can still leave the
             * answer outside, and then it is no answer */
            double x[RB_PASSBAND_MAX_TAPS];
            if (!least_norm_on(taps, n_set, set, e, x)) break;
            if (!(rb_passband_lp_error(taps, x, fm, delta) <= bound * (1 + 1e-6) + 1e-10)) break;
            memcpy(w, x, sizeof(double) * (size_t)taps);
            return RB_OK;
        }
        if (n_set == rows) break;
        set[n_set++] = best, passive[best] = 1;
        for (int inner = 0; inner < 4 * VEC; inner++) {
            double a[VEC][VEC], z[VEC];
            for (int j = 0; j < n_set; j++) memcpy(a[j], e[set[j]], sizeof(double) * rows);
            if (!least_squares(rows, n_set, a, f, z)) {
                /* numerically in the span of the others: out for good (2), as exact
                 * arithmetic would never have chosen it */
                passive[set[--n_set]] = 2, u[set[n_set]] = 0;
                break;
            }
            int positive = 1;
            for (int j = 0; j < n_set; j++) positive &= z[j] > 0;
            if (positive) {
                for (int j = 0; j < n_set; j++) u[set[j]] = z[j];
                break;
            }
            double alpha = 1;
            for (int j = 0; j < n_set; j++)
                if (z[j] <= 0) alpha = fmin(alpha, u[set[j]] / (u[set[j]] - z[j]));
            for (int j = 0; j < n_set; j++) u[set[j]] += alpha * (z[j] - u[set[j]]);
            for (int j = n_set - 1; j >= 0; j--)
                if (u[set[j]] <= 1e-15) passive[set[j]] = 0, u[set[j]] = 0, set[j] = set[--n_set];
        }
    }
    return RB_ERR_RUNTIME; /* not converged: w is as it was */
}

/* One offset: the minimax error into *t, the design's taps into w. The bound is the error the
 * minimax taps reach (so that they satisfy it), widened by RB_PASSBAND_SLACK. Where the
 * least-norm program does not converge (nearly exact designs, errors below about 1e-5, whose
 * constraints are nearly parallel) the minimax taps stay, counted in *kept. */
static int solve_offset(const minimax_lp *lp, double delta, double *w, double *t, int *kept)
{
    int st = solve_minimax(lp, delta, w, t);
    if (st) return st;
    double reached = fmax(*t, rb_passband_lp_error(lp->taps, w, lp->fm, delta));
    if (reached <= 1e-12) return RB_OK; /* the exact shift (offsets 0 and 1): the only taps */
    if (least_norm(lp->taps, lp->fm, delta, reached * (1 + RB_PASSBAND_SLACK) + 1e-12, w))
        ++*kept;
    return RB_OK;
}


int rb_passband_solve(int taps, double fm, double delta, int reversed, double *w,
                      double *lp_error)
{
    glp_term_out(GLP_OFF);
    minimax_lp lp = build_lp(taps, fm, reversed);
    int kept = 0, st = solve_offset(&lp, delta, w, lp_error, &kept);
    glp_delete_prob(lp.lp);
    return st;
}

/* Designs are few per run (one per spec): a small list, never freed. */
#define MAX_DESIGNS 64
static rb_passband designs[MAX_DESIGNS];
static int design_count;

static int design(rb_passband *p)
{
    glp_term_out(GLP_OFF);
    minimax_lp lp = build_lp(p->taps, p->fm, 0);
    int st = RB_OK, kept = 0;
    double started = rb_seconds();
    for (int j = 0; j <= p->offsets && st == RB_OK; j++) {
        double t, delta = (double)j / p->offsets, *w = &p->w[j * p->taps];
        st = solve_offset(&lp, delta, w, &t, &kept);
        p->lp_error = fmax(p->lp_error, t);
        p->true_error = fmax(p->true_error, rb_passband_true_error(p->taps, w, p->fm, delta));
    }
    glp_delete_prob(lp.lp);
    if (st) return st;
    double *slope = p->w + (size_t)(p->offsets + 1) * p->taps;
    for (int i = 0; i < p->offsets * p->taps; i++)
        slope[i] = (p->w[i + p->taps] - p->w[i]) * p->offsets;
    fprintf(stderr, "passband:n=%d,fm=%g: %d offsets designed in %.1f s, largest error %.3g "
                "(linearised %.3g)\n", p->taps, p->fm, p->offsets + 1, rb_seconds() - started,
                p->true_error, p->lp_error);
    if (kept)
        fprintf(stderr, "passband:n=%d,fm=%g: %d offsets keep GLPK's minimax taps (the least-norm "
                        "choice among them did not converge): this design may differ between "
                        "GLPK versions\n", p->taps, p->fm, kept);
    return st;
}

const rb_passband *rb_passband_design(int taps, double fm, int offsets)
{
    for (int i = 0; i < design_count; i++)
        if (designs[i].taps == taps && designs[i].fm == fm && designs[i].offsets == offsets)
            return &designs[i];
    if (design_count == MAX_DESIGNS) {
        rb_error("more than %d pass-band designs in one run", MAX_DESIGNS);
        return NULL;
    }
    rb_passband p = {taps, offsets, fm, calloc(RB_PASSBAND_TABLE(taps, offsets), sizeof(double)), 0, 0};
    if (!p.w) {
        rb_error("out of memory for a pass-band design");
        return NULL;
    }
    if (design(&p)) {
        free(p.w);
        return NULL;
    }
    designs[design_count] = p;
    return &designs[design_count++];
}
