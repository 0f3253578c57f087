#include "catalogue/passband.h"

#include "common.h"
#include "kernels/rb_shim.h" /* RB_PI */

#include <glpk.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>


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

/* min t over (w, t >= 0) subject to, for every grid frequency f and angle theta,
 * Re((H(f) - e^{i 2 pi f delta}) e^{-i theta}) <= t, i.e.
 * sum_k w_k cos(2 pi f k - theta) - t <= cos(2 pi f delta - theta). Only the right-hand
 * sides depend on delta. */
static glp_prob *build_lp(int taps, double fm)
{
    int m = taps / 2, ind[RB_PASSBAND_MAX_TAPS + 2]; /* GLPK counts from 1: taps, then t */
    double val[RB_PASSBAND_MAX_TAPS + 2];
    glp_prob *lp = glp_create_prob();
    glp_set_obj_dir(lp, GLP_MIN);
    glp_add_cols(lp, taps + 1);
    for (int c = 1; c <= taps; c++) glp_set_col_bnds(lp, c, GLP_FR, 0, 0);
    glp_set_col_bnds(lp, taps + 1, GLP_LO, 0, 0);
    glp_set_obj_coef(lp, taps + 1, 1);
    glp_add_rows(lp, RB_PASSBAND_GRID * RB_PASSBAND_DIRECTIONS);
    for (int i = 0, row = 1; i < RB_PASSBAND_GRID; i++) {
        double f = grid_frequency(fm, i, RB_PASSBAND_GRID);
        for (int d = 0; d < RB_PASSBAND_DIRECTIONS; d++, row++) {
            for (int k = -m; k <= m; k++) {
                ind[k + m + 1] = k + m + 1;
                val[k + m + 1] = cos(2 * RB_PI * f * k - direction(d));
            }
            ind[taps + 1] = taps + 1, val[taps + 1] = -1;
            glp_set_mat_row(lp, row, taps + 1, ind, val);
        }
    }
    return lp;
}

static void set_offset(glp_prob *lp, double fm, double delta)
{
    for (int i = 0, row = 1; i < RB_PASSBAND_GRID; i++) {
        double f = grid_frequency(fm, i, RB_PASSBAND_GRID);
        for (int d = 0; d < RB_PASSBAND_DIRECTIONS; d++, row++)
            glp_set_row_bnds(lp, row, GLP_UP, 0, cos(2 * RB_PI * f * delta - direction(d)));
    }
}

/* Solves for the current offset; dual simplex from the previous optimal basis (changing the
 * right-hand sides keeps it dual feasible), primal simplex when there is none. */
static int solve_offset(glp_prob *lp, int taps, double fm, double delta, int warm, double *w,
                        double *t)
{
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.meth = warm ? GLP_DUALP : GLP_PRIMAL;
    parm.tol_bnd = 1e-10;
    parm.tol_dj = 1e-10;
    set_offset(lp, fm, delta);
    int ret = glp_simplex(lp, &parm);
    if (ret != 0 || glp_get_status(lp) != GLP_OPT) {
        rb_error("GLPK found no optimum for passband:n=%d,fm=%g at offset %g (glp_simplex %d, "
                 "status %d)", taps, fm, delta, ret, glp_get_status(lp));
        return RB_ERR_RUNTIME;
    }
    for (int k = 0; k < taps; k++) w[k] = glp_get_col_prim(lp, k + 1);
    *t = glp_get_obj_val(lp);
    return RB_OK;
}

int rb_passband_solve(int taps, double fm, double delta, double *w, double *lp_error)
{
    glp_term_out(GLP_OFF);
    glp_prob *lp = build_lp(taps, fm);
    int st = solve_offset(lp, taps, fm, delta, 0, w, lp_error);
    glp_delete_prob(lp);
    return st;
}

/* Designs are few per run (one per spec): a small list, never freed. */
#define MAX_DESIGNS 64
static rb_passband designs[MAX_DESIGNS];
static int design_count;

static int design(rb_passband *p)
{
    glp_term_out(GLP_OFF);
    glp_prob *lp = build_lp(p->taps, p->fm);
    int st = RB_OK;
    double started = rb_seconds();
    for (int j = 0; j <= p->offsets && st == RB_OK; j++) {
        double t, delta = (double)j / p->offsets, *w = &p->w[j * p->taps];
        st = solve_offset(lp, p->taps, p->fm, delta, j > 0, w, &t);
        p->lp_error = fmax(p->lp_error, t);
        p->true_error = fmax(p->true_error, rb_passband_true_error(p->taps, w, p->fm, delta));
    }
    glp_delete_prob(lp);
    if (st) return st;
    double *slope = p->w + (size_t)(p->offsets + 1) * p->taps;
    for (int i = 0; i < p->offsets * p->taps; i++)
        slope[i] = (p->w[i + p->taps] - p->w[i]) * p->offsets;
    fprintf(stderr, "passband:n=%d,fm=%g: %d offsets designed in %.1f s, largest error %.3g "
                "(linearised %.3g)\n", p->taps, p->fm, p->offsets + 1, rb_seconds() - started,
                p->true_error, p->lp_error);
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
