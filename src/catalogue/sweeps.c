#include "catalogue/sweeps.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/lattice.h"
#include "catalogue/spectrum.h"
#include "catalogue/windows.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const rb_table1_row table1[] = {
    {"cosbell:r=1", "0.67", "0.096"},
    {"cosbell:r=1.5", "0.88", "0.002"},
    {"cosbell:r=2", "0.95", "0.00008"},
    {"gauss:sigma=0.5,r=2.5", "0.81", "0.014"},
    {"gauss:sigma=0.6,r=2", "0.90", "0.002"},
    {"gauss:sigma=0.75,r=2.5", "0.95", "0.0001"},
};

const rb_table1_row *rb_table1(int *count)
{
    *count = (int)RB_COUNT(table1);
    return table1;
}

static double wsinc_ripple(double xm)
{
    double p[RB_MAX_PARAMS] = {xm}, im;
    rb_filter f = rb_filter_make(rb_family_find("wsinc"), p);
    return rb_filter_transform(&f, 1, &im);
}

int rb_wsinc_zero_radii(double lo, double hi, double *radii, int cap)
{
    const double step = 0.02;
    int n = 0;
    double a = lo, ga = wsinc_ripple(a);
    for (int i = 1; a < hi - 1e-12 && n < cap; i++) {
        double b = fmin(lo + i * step, hi), gb = wsinc_ripple(b);
        if ((ga < 0) != (gb < 0)) {
            double x0 = a, x1 = b, g0 = ga;
            for (int it = 0; it < 60; it++) {
                double mid = (x0 + x1) / 2, gm = wsinc_ripple(mid);
                if ((gm < 0) == (g0 < 0)) x0 = mid, g0 = gm;
                else x1 = mid;
            }
            radii[n++] = (x0 + x1) / 2;
        }
        a = b, ga = gb;
    }
    return n;
}

/* A sweep being built: its filters so far. */
typedef struct {
    rb_filter *f;
    int count, cap;
} sweep_list;

/* Appends f unless the sweep holds it already (an alias and its spelled-out spec are one
 * filter: one row a sweep). */
static int push(sweep_list *l, rb_filter f)
{
    char spec[256], other[256];
    if (f.family < 0 || (rb_family(f.family)->table && !f.table)) return RB_ERR_RUNTIME; /* made
                                                           without its table (said already) */
    rb_filter_format(&f, spec, sizeof spec);
    for (int i = 0; i < l->count; i++) {
        rb_filter_format(&l->f[i], other, sizeof other);
        if (strcmp(spec, other) == 0) return RB_OK;
    }
    if (l->count == l->cap) {
        int next = l->cap ? 2 * l->cap : 64;
        rb_filter *p = realloc(l->f, next * sizeof *p);
        if (!p) return RB_ERR_RUNTIME;
        l->f = p;
        l->cap = next;
    }
    l->f[l->count++] = f;
    return RB_OK;
}

static int push_spec(sweep_list *l, const char *spec)
{
    rb_filter f;
    int st = rb_filter_parse(spec, &f);
    return st ? st : push(l, f);
}

static int push_specs(sweep_list *l, const char *const *specs, size_t count)
{
    int st = RB_OK;
    for (size_t i = 0; i < count && !st; i++) st = push_spec(l, specs[i]);
    return st;
}

/* A filter of the family from its defaults with one parameter changed. */
static rb_filter with_param(int family, int k, double v)
{
    rb_filter f = rb_family_default(family);
    f.p[k] = v;
    return rb_filter_make(family, f.p);
}

static int cubic_mesh(sweep_list *l)
{
    int st = RB_OK, cubic = rb_family_find("cubic");
    for (int b = 0; b <= 9 && !st; b++)
        for (int c = 0; c <= 9 && !st; c++) {
            double p[RB_MAX_PARAMS] = {b / 9.0, c / 9.0};
            st = push(l, rb_filter_make(cubic, p));
        }
    return st;
}

static int wsinc(sweep_list *l)
{
    int st = RB_OK, family = rb_family_find("wsinc"), r = rb_family_role(family, RB_ROLE_RADIUS);
    double radii[64];
    for (int i = 0; i <= 200 && !st; i++) st = push(l, with_param(family, r, 2 + i * 0.02));
    int n = rb_wsinc_zero_radii(2, 6, radii, 64);
    for (int i = 0; i < n && !st; i++) st = push(l, with_param(family, r, radii[i]));
    return st;
}

static int paper_table1(sweep_list *l)
{
    int st = RB_OK;
    for (size_t i = 0; i < RB_COUNT(table1) && !st; i++) st = push_spec(l, table1[i].spec);
    return st;
}

static int named(sweep_list *l)
{
    static const char *const specs[] = {
        "tent", "bspline", "catmull-rom", "mitchell", "cubic:B=0.5,C=0.85",
        "cubic:B=0.26,C=0.1", "cubic:B=0,C=1", "rcosbell:r=1", "rcosbell:r=1.5",
        "rcosbell:r=2", "w3sinc:r=3", "w3sinc:r=4", "w3sinc:r=5", "w3sinc:r=6",
        "passband:n=5,fm=0.3", "passband:n=9,fm=0.4", "cubic-prefiltered", "omoms", "lanczos3",
        "sinc:r=3,norm=sum", "spline36"};
    return push_specs(l, specs, RB_COUNT(specs));
}

/* Every family on a lattice (CC: those not on BCC or FCC) at its defaults; with `prefiltered`,
 * each followed by its prefiltered filter where it has one (RB_ROLE_PREFILTER). */
static int every_family(sweep_list *l, int on_lattice, int prefiltered)
{
    int st = RB_OK;
    for (int i = 0; i < rb_family_count() && !st; i++) {
        if ((rb_family(i)->lattice != RB_LATTICE_CC) != on_lattice) continue;
        int k = rb_family_role(i, RB_ROLE_PREFILTER);
        st = push(l, rb_family_default(i));
        if (!st && prefiltered && k >= 0 && rb_family(i)->params[k].def == 0)
            st = push(l, with_param(i, k, 1));
    }
    return st;
}

static int catalogue(sweep_list *l)
{
    int na, st = every_family(l, 0, 0);
    const rb_alias_info *aliases = rb_aliases(&na);
    for (int i = 0; i < na && !st; i++) {
        rb_filter f = rb_alias_filter(&aliases[i]);
        if (rb_filter_weights_exact(&f)) st = push(l, f); /* no transform: metrics refuses */
    }
    return st;
}

static int lattices(sweep_list *l) { return every_family(l, 1, 1); }

/* B-splines of degree 0..7, the cardinal ones of degree 2..7 (1 and 0 interpolate already),
 * o-MOMS 3 and 5, the Panorama-Tools splines, the windowed sincs of half-width 3 and 4 with
 * every window and both normalisations. */
static int modern(sweep_list *l)
{
    static const char *const fixed[] = {"omoms:n=3", "omoms:n=5", "spline16", "spline36",
                                        "spline64"};
    char spec[96];
    int st = RB_OK;
    for (int n = 0; n <= 7 && !st; n++) {
        snprintf(spec, sizeof spec, "bspline:n=%d", n);
        st = push_spec(l, spec);
    }
    for (int n = 2; n <= 7 && !st; n++) {
        snprintf(spec, sizeof spec, "bspline:n=%d,prefilter=yes", n);
        st = push_spec(l, spec);
    }
    if (!st) st = push_specs(l, fixed, RB_COUNT(fixed));
    for (int r = 3; r <= 4; r++)
        for (int w = 0; rb_window_names[w]; w++)
            for (int sum = 0; sum <= 1 && !st; sum++) {
                snprintf(spec, sizeof spec, "sinc:r=%d,window=%s%s", r, rb_window_names[w],
                         sum ? ",norm=sum" : "");
                st = push_spec(l, spec);
            }
    return st;
}

/* The sweeps, in the order `list` prints them. A new sweep is one row and its builder. */
static const struct {
    const char *name, *holds;
    int (*build)(sweep_list *l);
} sweeps[] = {
    {"cubic-mesh", "the cubics B, C = 0, 1/9, ..., 1 (100)", cubic_mesh},
    {"wsinc", "wsinc x_m = 2..6 by 0.02, then the radii where h^(1,0,0) = 0", wsinc},
    {"table1", "the six filters of the paper's Table 1", paper_table1},
    {"named", "the paper's filters and a few of the field's (21)", named},
    {"catalogue", "every CC family at its defaults, then the aliases not among them (texture "
                  "weights left out)", catalogue},
    {"lattices", "every BCC and FCC family at its defaults, then prefiltered where it can be",
     lattices},
    {"modern", "B-splines of every degree plain and prefiltered, o-MOMS, the Panorama splines, "
               "windowed sincs of radius 3 and 4 with every window and both normalisations",
     modern},
};

int rb_sweep(const char *name, rb_filter **out, int *count)
{
    sweep_list l = {0};
    size_t i = 0;
    while (i < RB_COUNT(sweeps) && strcmp(sweeps[i].name, name) != 0) i++;
    *out = NULL;
    *count = 0;
    if (i == RB_COUNT(sweeps)) {
        char names[256];
        size_t used = 0;
        for (size_t k = 0; k < RB_COUNT(sweeps) && used < sizeof names; k++)
            used += (size_t)snprintf(names + used, sizeof names - used, "%s%s", k ? ", " : "",
                                     sweeps[k].name);
        rb_error("unknown sweep '%s' (allowed: %s)", name, names);
        return RB_ERR_INPUT;
    }
    int st = sweeps[i].build(&l);
    if (st) {
        free(l.f);
        if (st == RB_ERR_RUNTIME) rb_error("out of memory for sweep %s", name);
        return st;
    }
    *out = l.f;
    *count = l.count;
    return RB_OK;
}

void rb_sweep_list(FILE *out)
{
    fprintf(out, "Sweeps (--sweep NAME):\n");
    for (size_t i = 0; i < RB_COUNT(sweeps); i++) {
        char first[32];
        snprintf(first, sizeof first, "  %s", sweeps[i].name);
        rb_print_wrapped(out, first, 15, sweeps[i].holds);
    }
}
