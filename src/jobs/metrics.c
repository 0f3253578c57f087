#include "jobs/metrics.h"

#include "io/columns.h"
#include "io/csv.h"
#include "kernels/transform.h"
#include "catalogue/boxspline.h"
#include "catalogue/lattice.h"
#include "catalogue/prefilter.h"
#include "catalogue/quad.h"
#include "catalogue/spectrum.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FREQ_ORDER 16  /* per frequency panel */
#define GROUPS 64      /* work-groups of the grid sum */

void rb_metrics_init(rb_metrics_ctx *ctx, rb_cl *cl)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->cl = cl;
    ctx->fp64 = -1; /* decided from the device when first used */
}

/* Whether the kernels run in double: where the device can, unless fp32 was asked for. */
static int use_fp64(rb_metrics_ctx *ctx)
{
    if (ctx->fp64 < 0) ctx->fp64 = ctx->cl->fp64;
    return ctx->fp64 && ctx->cl->fp64;
}


static int spherical(const rb_filter *f) { return rb_family_symmetry(f->family) == RB_SPHERICAL; }

/* The support's nodes with their masses (rb_transform_mass), made once for the many
 * transforms of P_w and of the order search: the profile is not taken again at every
 * frequency (a sum-normalised filter's is ten profiles). */
typedef struct {
    int spherical, n;
    double *x, *mass;
} weighed_nodes;

static int weighed_support(const rb_filter *f, int refine, weighed_nodes *t)
{
    t->spherical = spherical(f);
    t->n = rb_filter_nodes(f, refine, &t->x, &t->mass);
    for (int q = 0; q < t->n; q++) t->mass[q] = rb_transform_mass(f, t->x[q], t->mass[q]);
    return t->n;
}

static double weighed_transform(const weighed_nodes *t, double freq, double *im)
{
    double re = 0, ims = 0, omega = 2 * RB_PI * freq;
    for (int q = 0; q < t->n; q++) rb_transform_node(t->spherical, omega, t->x[q], t->mass[q], &re, &ims);
    *im = ims;
    return re;
}

static void weighed_free(weighed_nodes *t)
{
    free(t->x);
    free(t->mass);
}

static double squared_weight(double x, const void *f)
{
    double dw, h = rb_filter_weight(f, x, &dw);
    return h * h;
}

static double squared_radial(double r, const void *f) { return 4 * RB_PI * r * r * squared_weight(r, f); }

/* Parseval (paper §5.2): E in the space domain, where the support is finite, on panels of
 * half a sample at most. */
static double total_energy(const rb_filter *f)
{
    rb_breaks b = rb_breaks_finer(rb_filter_breaks(f), 0.5);
    if (spherical(f)) return rb_integrate(squared_radial, f, 0, f->radius, &b);
    double lo, hi;
    rb_filter_extent(f, &lo, &hi);
    double e1 = rb_integrate(squared_weight, f, lo, hi, &b);
    return e1 * e1 * e1;
}

/* The marginal m(x) = int int h(x, y, z) dy dz: h_s for a separable filter, 2 pi int_|x|^r
 * s h_r(s) ds for a spherical one. The step response is its running integral. */
static double marginal(double x, const void *ctx)
{
    const rb_filter *f = ctx;
    double dw;
    if (!spherical(f)) return rb_filter_weight(f, x, &dw);
    double a = fabs(x), sum = 0, gx[RB_SPACE_ORDER * 32], gw[RB_SPACE_ORDER * 32];
    if (a >= f->radius) return 0;
    rb_breaks b = rb_breaks_finer(rb_filter_breaks(f), 0.5);
    int n = rb_quad_nodes(a, f->radius, &b, RB_SPACE_ORDER, gx, gw);
    for (int i = 0; i < n; i++) sum += gw[i] * 2 * RB_PI * gx[i] * rb_filter_weight(f, gx[i], &dw);
    return sum;
}

/* O = max_x (step * h)(x) - 1 (paper §5.1). The step response S(x) = int_lo^x m of the
 * marginal m (integral 1 over [lo, end]) rises to its maxima where m changes sign from + to -,
 * or reaches 1 at x = end, so O >= 0. m is scanned at 1/64 sample (finer where its knots are),
 * each sign change found by bisection and S integrated exactly there (panels at the knots). */
static double overshoot(rb_integrand m, const void *ctx, double lo, double end, const rb_breaks *knots)
{
    const double step = fmin(1.0 / 64, knots->period);
    double best = 1, s = 0;
    for (double x = lo; x < end; x += step) {
        double hi = fmin(x + step, end), m_lo = m(x, ctx), m_hi = m(hi, ctx);
        if (m_lo > 0 && (m_hi < 0 || (m_hi == 0 && hi < end))) {
            double a = x, b = hi;
            for (int it = 0; it < 60; it++) {
                double mid = (a + b) / 2;
                if (m(mid, ctx) > 0) a = mid;
                else b = mid;
            }
            best = fmax(best, s + rb_integrate(m, ctx, x, a, knots));
        }
        s += rb_integrate(m, ctx, x, hi, knots);
    }
    return best - 1;
}

/* A CC family's: the marginal over its support (a spherical one's from -r). */
static double step_overshoot(const rb_filter *f)
{
    const rb_breaks knots = rb_filter_breaks(f);
    double lo, end;
    rb_filter_extent(f, &lo, &end);
    if (spherical(f)) lo = -end;
    return overshoot(marginal, f, lo, end, &knots);
}

typedef struct {
    const weighed_nodes *t; /* of the support */
    double k;               /* the lattice point (separable: on one axis), or its distance */
} ripple_ctx;

static double gauss1(double d)
{
    const double s = RB_RIPPLE_SIGMA;
    return exp(-d * d / (2 * s * s)) / (sqrt(2 * RB_PI) * s);
}

/* Separable: the Gaussian and |h^|^2 both factor over the axes, so P_w needs only the 1D
 * A_k = int g1(f - k) |h1^(f)|^2 df. */
static double separable_ripple(double freq, const void *p)
{
    const ripple_ctx *c = p;
    double im, re = weighed_transform(c->t, freq, &im);
    return gauss1(freq - c->k) * (re * re + im * im);
}

/* Spherical: around a lattice point at distance k, the Gaussian averaged over the sphere
 * |f| = rho is closed form, int_{S^2} g(rho u - k) du rho^2 = (rho / k) [g1(rho - k) -
 * g1(rho + k)], leaving a radial integral. */
static double spherical_ripple(double rho, const void *p)
{
    const ripple_ctx *c = p;
    double im, re = weighed_transform(c->t, rho, &im);
    return re * re * rho / c->k * (gauss1(rho - c->k) - gauss1(rho + c->k));
}

/* The half-width of the window about a lattice point where its Gaussian counts: beyond 10 sigma
 * it holds 1.5e-23 of its mass (at 6 sigma, 2e-9: that left P_w up to 1e-8 short, 1.6e-3 of
 * it for bspline:n=7,prefilter=yes, where the Gaussians of k = +-1 reach the pass band). */
#define RIPPLE_WINDOW (10 * RB_RIPPLE_SIGMA)

/* int g1(f - k) F(f) df over k +- RIPPLE_WINDOW, no lower than lo (spherical: rho >= 0), on
 * six panels (the Gaussian on 3.3 sigma: 20 points integrate it to rounding). */
static double near_lattice_point(rb_integrand term, ripple_ctx *c, double k, double lo)
{
    rb_breaks b = rb_breaks_every(RIPPLE_WINDOW / 3);
    c->k = k;
    return rb_integrate(term, c, fmax(lo, k - RIPPLE_WINDOW), k + RIPPLE_WINDOW, &b);
}

double rb_metrics_ripple_postaliasing(const rb_filter *f, int reach)
{
    double total = 0, top = sqrt(3) * (reach + RIPPLE_WINDOW);
    weighed_nodes t;
    ripple_ctx c = {&t, 0};
    if (weighed_support(f, (int)ceil(top / sqrt(3)), &t) < 0) {
        total = NAN;
    } else if (!spherical(f)) { /* sum over the cube of A_kx A_ky A_kz, less k = 0 */
        double a0 = near_lattice_point(separable_ripple, &c, 0, -INFINITY), line = a0, a = 1;
        /* A_k falls at least as k^-4: once below rounding, the rest adds nothing (a stop at
         * 1e-12 of the line left P_w of omoms:n=5 1e-11 short) */
        for (int k = 1; k <= reach && a > 1e-17 * line; k++)
            line += 2 * (a = near_lattice_point(separable_ripple, &c, k, -INFINITY));
        total = line * line * line - a0 * a0 * a0; /* |h1^|^2 is even: A_-k = A_k */
    } else { /* lattice points grouped by |k|^2 */
        for (int q = 1; q <= 3 * reach * reach; q++) {
            int points = 0;
            for (int i = -reach; i <= reach; i++)
                for (int j = -reach; j <= reach; j++)
                    for (int l = -reach; l <= reach; l++) points += i * i + j * j + l * l == q;
            if (points) total += points * near_lattice_point(spherical_ripple, &c, sqrt(q), 0);
        }
    }
    weighed_free(&t);
    return total;
}

/* Frequency nodes over [0, 1/2] (|h^|^2 of a real filter is even in each axis, asymmetric
 * filters included, so the cube is 8 octants; weights doubled per axis), enough panels for |h^|^2, whose content reaches 2r cycles per unit f. */
static int frequency_nodes(const rb_metrics_ctx *ctx, const rb_filter *f, double *x, double *w)
{
    int per_half = ctx->grid ? ctx->grid : FREQ_ORDER * (1 + (int)ceil(f->radius / 4));
    rb_breaks b = rb_breaks_every(0.5 / (per_half / FREQ_ORDER));
    int n = rb_quad_nodes(0, 0.5, &b, FREQ_ORDER, x, w);
    for (int i = 0; i < n; i++) w[i] *= 2;
    return n;
}

/* One program per family and words placement (built once per run: rb_cl_build caches it). */
static int program_for(rb_metrics_ctx *ctx, const rb_filter *f, cl_program *program)
{
    char options[192];
    rb_family_build_options(f->family, use_fp64(ctx), options, sizeof options);
    rb_cl_words_option(ctx->cl, f, use_fp64(ctx), options, sizeof options);
    return rb_cl_build(ctx->cl, "metrics.cl", options, program);
}

/* The frequencies the table needs: the 1D nodes (separable) or |f| of every grid point
 * (spherical), then the ripple points: 0 and 1 (separable) or 1, sqrt 2, sqrt 3. */
static double *table_frequencies(const rb_filter *f, const double *x, int n, size_t *count)
{
    size_t grid = spherical(f) ? (size_t)n * n * n : (size_t)n;
    double *freqs = malloc((grid + 3) * sizeof(double));
    if (!freqs) return NULL;
    if (spherical(f)) {
        for (size_t g = 0; g < grid; g++) {
            double a = x[g % n], b = x[g / n % n], c = x[g / ((size_t)n * n)];
            freqs[g] = sqrt(a * a + b * b + c * c);
        }
        freqs[grid] = 1, freqs[grid + 1] = sqrt(2.0), freqs[grid + 2] = sqrt(3.0);
        *count = grid + 3;
    } else {
        memcpy(freqs, x, n * sizeof(double));
        freqs[grid] = 0, freqs[grid + 1] = 1;
        *count = grid + 2;
    }
    return freqs;
}

typedef struct {
    cl_mem words, freqs, sx, sw, table, gw, partial;
} metric_buffers;

static void release_buffers(metric_buffers *b)
{
    cl_mem *all[] = {&b->words, &b->freqs, &b->sx, &b->sw, &b->table, &b->gw, &b->partial};
    for (size_t i = 0; i < RB_COUNT(all); i++)
        if (*all[i]) clReleaseMemObject(*all[i]);
}

static size_t real_size(int fp64) { return fp64 ? sizeof(double) : sizeof(float); }

static int run_transform(rb_cl *cl, cl_program program, metric_buffers *b, int count, int nodes)
{
    int st = RB_OK;
    cl_kernel k = NULL;
    double ms;
    if ((st = rb_cl_kernel(program, "transform", &k)) ||
        (st = rb_cl_args(k, RB_ARG(b->words), RB_ARG(b->freqs), RB_ARG(count), RB_ARG(b->sx),
                         RB_ARG(b->sw), RB_ARG(nodes), RB_ARG(b->table))))
        goto cleanup;
    st = rb_cl_run_once(cl, &(rb_cl_launch){k, 1, {(size_t)count}, {0}}, 1, &ms);
cleanup:
    if (k) clReleaseKernel(k);
    return st;
}

/* Local size: a power of two within the kernel's limits (group size, the side's size and its
 * local memory: one real an item), at most 128. */
static int run_sum(rb_cl *cl, int fp64, cl_program program, metric_buffers *b, int n,
                   double *inband)
{
    int st = RB_OK;
    cl_kernel k = NULL;
    rb_cl_launch launch;
    double partial[GROUPS], ms;
    if ((st = rb_cl_kernel(program, "sum_grid", &k)) ||
        (st = rb_cl_launch_sized(cl, k, 1, (size_t[]){128 * GROUPS}, (size_t[]){128}, &launch)))
        goto cleanup;
    size_t local = launch.local[0];
    while (local > 1 && local * real_size(fp64) > cl->local_mem) local /= 2;
    launch.local[0] = local;
    launch.global[0] = local * GROUPS;
    if ((st = rb_cl_args(k, RB_ARG(b->table), RB_ARG(n), RB_ARG(b->gw),
                         RB_LOCAL(local * real_size(fp64)), RB_ARG(b->partial))) ||
        (st = rb_cl_run_once(cl, &launch, 1, &ms)) ||
        (st = rb_cl_read_reals(cl, fp64, b->partial, GROUPS, partial)))
        goto cleanup;
    double sum = 0, carry = 0; /* Kahan, as on the device */
    for (int i = 0; i < GROUPS; i++) {
        double y = partial[i] - carry, t = sum + y;
        carry = (t - sum) - y;
        sum = t;
    }
    *inband = sum;
cleanup:
    if (k) clReleaseKernel(k);
    return st;
}

static void ripple(const rb_filter *f, const double *table, size_t count, double *out)
{
    const double *t = table + 2 * (count - (spherical(f) ? 3 : 2));
    double m0 = hypot(t[0], t[1]), m1 = hypot(t[2], t[3]);
    if (spherical(f)) {
        out[0] = m0, out[1] = m1, out[2] = hypot(t[4], t[5]);
    } else { /* |h^(1)| |h^(0)|^2 and so on */
        out[0] = m1 * m0 * m0, out[1] = m1 * m1 * m0, out[2] = m1 * m1 * m1;
    }
}

/* What the device's grid sum takes: the frequencies (freq_reals each: 1, or 3 on a lattice),
 * the transform's nodes (sx_reals reals each, with their weights sw; a lattice: its gain's
 * words, sw NULL), and the sum's weights gw over its n (CC: nodes an axis; a lattice: points). */
typedef struct {
    const double *freqs;
    size_t count, freq_reals;
    const double *sx, *sw;
    int nodes, sx_reals;
    const double *gw;
    int n;
} grid_input;

/* The sum of gw |h^|^2 into *inband and the transform at every frequency into table (re, im). */
static int run_grid(rb_metrics_ctx *ctx, const rb_filter *f, const grid_input *g, double *inband,
                    double *table)
{
    rb_cl *cl = ctx->cl;
    metric_buffers b = {0};
    cl_program program;
    int st, fp64 = use_fp64(ctx);
    const double none = 0; /* an OpenCL buffer has at least one element */
    int nodes = g->nodes > 0 ? g->nodes : 1;
    if ((st = program_for(ctx, f, &program))) return st;
    if ((st = rb_cl_filter_buffer(cl, f, fp64, &b.words)) ||
        (st = rb_cl_real_buffer(cl, fp64, g->freqs, g->count * g->freq_reals, &b.freqs)) ||
        (st = rb_cl_real_buffer(cl, fp64, g->nodes ? g->sx : &none, g->nodes ? (size_t)nodes * g->sx_reals : 1, &b.sx)) ||
        (st = rb_cl_real_buffer(cl, fp64, g->nodes && g->sw ? g->sw : &none, g->nodes && g->sw ? nodes : 1, &b.sw)) ||
        (st = rb_cl_real_buffer(cl, fp64, g->gw, g->n, &b.gw)) ||
        (st = rb_cl_buffer(cl, CL_MEM_READ_WRITE, 2 * g->count * real_size(fp64), NULL, &b.table)) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, GROUPS * real_size(fp64), NULL, &b.partial)) ||
        (st = run_transform(cl, program, &b, (int)g->count, g->nodes)) ||
        (st = run_sum(cl, fp64, program, &b, g->n, inband)) ||
        (st = rb_cl_read_reals(cl, fp64, b.table, 2 * g->count, table)))
        goto cleanup;
cleanup:
    clReleaseProgram(program);
    release_buffers(&b);
    return st;
}

static int device_inband(rb_metrics_ctx *ctx, const rb_filter *f, const double *sx,
                         const double *sw, int nodes, rb_metrics *m)
{
    double fx[FREQ_ORDER * 64], fw[FREQ_ORDER * 64], *freqs = NULL, *table = NULL;
    size_t count = 0;
    int n = frequency_nodes(ctx, f, fx, fw), st;
    if (!(freqs = table_frequencies(f, fx, n, &count)) || !(table = malloc(2 * count * sizeof(double)))) {
        free(freqs);
        return rb_no_memory("the frequency grid");
    }
    grid_input g = {freqs, count, 1, sx, sw, nodes, 1, fw, n};
    if (!(st = run_grid(ctx, f, &g, &m->inband, table))) ripple(f, table, count, m->ripple);
    free(freqs);
    free(table);
    return st;
}

/* A lattice family (SPEC §17): its DC-spline, its gain's words (rb_lattice_gain), and the points
 * of its Nyquist region with weights over the region's volume (so that their sum is the
 * region's mean), as the device sums them. */
#define LATTICE_ORDER 16 /* Gauss–Legendre points an axis of each tetrahedron of the region */
#define GAIN_WORDS (RB_GAIN_W_HEADER + 3 * RB_BOX_MAX_DIRECTIONS + 4 * (RB_SPLINE_MAX_TAPS + RB_LATTICE_SAMPLED_MAX))
typedef struct {
    int kind, words;
    rb_lattice_spline spline;
    double gain[GAIN_WORDS];
    int count;
    double *points, *weights;
} lattice_grid;

static int lattice_family(const rb_filter *f) { return rb_family_symmetry(f->family) == RB_BOX; }

static double lattice_gain(const lattice_grid *g, const double omega[3])
{
    return rb_lattice_gain(g->gain, omega);
}

static int sampled(const lattice_grid *g) { return (int)g->gain[2]; }

/* The gain's words: the spline's directions and taps, and a prefiltered family's sampled kernel
 * (an error where its kernel filter cannot be made). */
static int gain_words(const rb_filter *f, lattice_grid *g)
{
    static double p[3 * RB_LATTICE_SAMPLED_MAX], phi[RB_LATTICE_SAMPLED_MAX]; /* not re-entrant */
    const rb_lattice_spline *s = &g->spline;
    rb_filter kernel;
    int points = 0, st;
    if (rb_filter_prefiltered(f)) {
        if ((st = rb_filter_kernel(f, &kernel))) return st;
        points = rb_lattice_sampled_kernel(&kernel, g->kind, p, phi);
    }
    double *w = g->gain + RB_GAIN_W_HEADER;
    g->gain[0] = s->box.n, g->gain[1] = s->taps, g->gain[2] = points;
    for (int i = 0; i < s->box.n; i++, w += 3) memcpy(w, s->box.xi[i], 3 * sizeof *w);
    for (int t = 0; t < s->taps; t++, w += 4) memcpy(w, s->offset[t], 3 * sizeof *w), w[3] = s->weight[t];
    for (int q = 0; q < points; q++, w += 4) memcpy(w, p + 3 * q, 3 * sizeof *w), w[3] = phi[q];
    g->words = (int)(w - g->gain);
    return RB_OK;
}

/* The gain alone (order 0: no region's points). */
static int lattice_setup(const rb_metrics_ctx *ctx, const rb_filter *f, int order, lattice_grid *g)
{
    g->kind = rb_family_lattice(f->family);
    g->spline = rb_family_spline(f->family);
    g->count = 0, g->points = g->weights = NULL;
    int st = gain_words(f, g);
    if (st || !order) return st;
    order = ctx->grid ? (ctx->grid < 32 ? ctx->grid : 32) : order; /* rb_quad_nodes: 32 at most */
    if ((g->count = rb_lattice_nyquist_nodes(g->kind, order, &g->points, &g->weights)) < 0)
        return rb_no_memory("the Nyquist region's nodes");
    double volume = rb_lattice_density(g->kind, 1);
    for (int i = 0; i < g->count; i++) g->weights[i] /= volume;
    return RB_OK;
}

static void lattice_free(lattice_grid *g)
{
    free(g->points);
    free(g->weights);
}

static int lattice_inband(rb_metrics_ctx *ctx, const rb_filter *f, const lattice_grid *lg,
                          rb_metrics *m)
{
    double *table = malloc(2 * (size_t)lg->count * sizeof(double));
    if (!table) return rb_no_memory("the frequency grid");
    grid_input g = {lg->points, (size_t)lg->count, 3, lg->gain, NULL, lg->words, 1, lg->weights, lg->count};
    int st = run_grid(ctx, f, &g, &m->inband, table);
    free(table);
    return st;
}

/* The autocorrelation a(p) = int m(x) m(x + p) dx of m = rho h = sum_t c_t M(x - d_t) at the
 * lattice points p: sum over tap pairs of c_t c_u M2(p + d_t - d_u), M2 = M * M the box spline
 * of M's columns twice (M symmetric; rb_box_value), each M2 value once for the cube's 48
 * symmetries of its point. Into terms as cosine terms (p, then a(p): rb_cosine_sum), at most
 * AUTOCORRELATION_MAX (bcc-cubic has 1729 nonzero of 2662 candidates); their count, -1 where
 * the columns twice are more than rb_box holds or the terms more than that (E is then NAN). */
#define AUTOCORRELATION_MAX 2048
typedef struct {
    rb_box twice;
    int keys;
    double key[AUTOCORRELATION_MAX][3], value[AUTOCORRELATION_MAX];
} doubled_box;

static double doubled_value(doubled_box *d, const double *x)
{
    double s[3] = {fabs(x[0]), fabs(x[1]), fabs(x[2])};
    for (int r = 0; r < 2; r++) /* sorted |x|: the symmetry's representative */
        for (int i = 0; i < 2 - r; i++)
            if (s[i] > s[i + 1]) {
                double t = s[i];
                s[i] = s[i + 1], s[i + 1] = t;
            }
    for (int k = 0; k < d->keys; k++)
        if (!memcmp(d->key[k], s, sizeof s)) return d->value[k];
    double v = rb_box_value(&d->twice, s, NULL);
    if (d->keys < AUTOCORRELATION_MAX) memcpy(d->key[d->keys], s, sizeof s), d->value[d->keys++] = v;
    return v;
}

static double largest_component(const double *v) { return fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2]))); }

/* M2's half-width along an axis, at most: the largest over the axes of sum |xi_a| over M's
 * columns (M2 has each twice, half of each). */
static double doubled_reach(const rb_box *b)
{
    double reach = 0;
    for (int a = 0; a < 3; a++) {
        double sum = 0;
        for (int i = 0; i < b->n; i++) sum += fabs(b->xi[i][a]);
        reach = fmax(reach, sum);
    }
    return reach;
}

static int autocorrelation(const lattice_grid *g, double *terms)
{
    static doubled_box d; /* 64 KB: not on the stack, not re-entrant */
    const rb_lattice_spline *s = &g->spline;
    if (2 * s->box.n > RB_BOX_MAX_DIRECTIONS) return -1;
    d.twice = s->box, d.keys = 0;
    for (int i = 0; i < s->box.n; i++) memcpy(d.twice.xi[s->box.n + i], s->box.xi[i], sizeof d.twice.xi[0]);
    d.twice.n = 2 * s->box.n;
    double reach = doubled_reach(&s->box), spread = 0; /* the taps' */
    for (int t = 0; t < s->taps; t++) spread = fmax(spread, 2 * largest_component(s->offset[t]));
    reach += spread;
    int r = (int)ceil(reach), count = 0, cosets = rb_lattice_cosets(g->kind);
    for (int c = 0; c < cosets; c++)
        for (int z = -r; z <= r; z++)
            for (int y = -r; y <= r; y++)
                for (int x = -r; x <= r; x++) {
                    double p[3] = {x + rb_coset_offset(g->kind, c, 0), y + rb_coset_offset(g->kind, c, 1),
                                   z + rb_coset_offset(g->kind, c, 2)}, v = 0;
                    for (int t = 0; t < s->taps; t++)
                        for (int u = 0; u < s->taps; u++) {
                            double e[3];
                            for (int k = 0; k < 3; k++) e[k] = p[k] + s->offset[t][k] - s->offset[u][k];
                            v += s->weight[t] * s->weight[u] * doubled_value(&d, e);
                        }
                    if (v != 0 && count == AUTOCORRELATION_MAX) return -1;
                    if (v != 0) {
                        memcpy(terms + 4 * count, p, sizeof p);
                        terms[4 * count++ + 3] = v;
                    }
                }
    return count;
}

/* E = (1 / |R|) int |gain|^2 over R^3 (SPEC §17) = (1 / |R|) int_R B / |A|^2 over the region:
 * B(w) = sum_k |m^(w + k)|^2 over the dual lattice = (1 / rho) sum_p a(p) cos(2 pi w . p)
 * (Poisson's formula on the autocorrelation, a finite sum), A the sampled kernel's transform
 * that a prefiltered family divides by (else 1). Not prefiltered, that is a(0) / rho exactly. */
static double lattice_energy(const lattice_grid *g)
{
    static double a[4 * AUTOCORRELATION_MAX]; /* not re-entrant */
    int count = autocorrelation(g, a);
    double rho = rb_lattice_density(g->kind, 1), sum = 0;
    if (count < 0) return NAN;
    for (int i = 0; i < count && !sampled(g); i++)
        if (a[4 * i] == 0 && a[4 * i + 1] == 0 && a[4 * i + 2] == 0) return a[4 * i + 3] / rho;
    const double *symbol = g->gain + RB_GAIN_W_HEADER + 3 * (int)g->gain[0] + 4 * (int)g->gain[1];
    for (int q = 0; q < g->count; q++) {
        const double *w = g->points + 3 * q;
        double A = rb_cosine_sum(symbol, sampled(g), w);
        sum += g->weights[q] * rb_cosine_sum(a, count, w) / rho / (A * A);
    }
    return sum;
}

/* A lattice family's marginal along x, m(x) = rho int int h dy dz (integral 1). Its transform is
 * the gain on the x axis, D(w) prod sinc(w xi_x) / A(w): D the taps' and A the sampled kernel's
 * transforms, both of period 2 in w (the taps' and the lattice points' x are multiples of 1/2),
 * the product the 1D box spline of the directions' nonzero x components, all one length s
 * (1/2 for BCC's and FCC's directions, 1 for the axes): the centred B-spline of degree n - 1 on
 * knots s apart, beta(x / s) / s. So m(x) = sum_j C_j beta((x - j/2) / s) / s, C_j the Fourier
 * coefficients of D / A, their mean over a period by the trapezoidal rule on MARGINAL_NODES
 * points (exact for a trigonometric polynomial below that degree, spectrally accurate for a
 * prefilter's smooth ratio), kept to the last above 1e-17 of C_0. */
#define MARGINAL_REACH 64
#define MARGINAL_NODES 1024
typedef struct {
    int degree, reach;
    double knot; /* s */
    double c[2 * MARGINAL_REACH + 1]; /* C_j at j + MARGINAL_REACH */
} lattice_marginal;

/* The centred B-spline of degree d: (1/d!) sum_k (-1)^k C(d+1, k) (y + (d+1)/2 - k)_+^d. */
static double centred_bspline(int d, double y)
{
    double sum = 0, binomial = 1, factorial = 1;
    if (fabs(y) >= (d + 1) / 2.0) return 0;
    for (int k = 1; k <= d; k++) factorial *= k;
    for (int k = 0; k <= d + 1; k++) {
        double t = y + (d + 1) / 2.0 - k;
        if (t > 0) sum += (k % 2 ? -1 : 1) * binomial * pow(t, d);
        binomial = binomial * (d + 1 - k) / (k + 1);
    }
    return sum / factorial;
}

static double lattice_marginal_value(double x, const void *ctx)
{
    const lattice_marginal *m = ctx;
    double sum = 0;
    for (int j = -m->reach; j <= m->reach; j++)
        sum += m->c[j + MARGINAL_REACH] * centred_bspline(m->degree, (x - j / 2.0) / m->knot) / m->knot;
    return sum;
}

/* O of a lattice family (NAN where the directions' nonzero x components are not all 1/2 or all
 * 1). */
static double lattice_overshoot(const lattice_grid *g)
{
    lattice_marginal m = {-1, 0, 0, {0}};
    const double *taps = g->gain + RB_GAIN_W_HEADER + 3 * (int)g->gain[0];
    const double *symbol = taps + 4 * (int)g->gain[1];
    for (int i = 0; i < g->spline.box.n; i++) {
        double a = fabs(g->spline.box.xi[i][0]);
        if (a == 0) continue;
        if ((a != 0.5 && a != 1) || (m.knot && a != m.knot)) return NAN;
        m.knot = a, m.degree++;
    }
    for (int q = 0; q < MARGINAL_NODES; q++) {
        double w[3] = {-1 + 2.0 * q / MARGINAL_NODES, 0, 0};
        double ratio = rb_cosine_sum(taps, (int)g->gain[1], w) /
                       (sampled(g) ? rb_cosine_sum(symbol, sampled(g), w) : 1);
        for (int j = -MARGINAL_REACH; j <= MARGINAL_REACH; j++)
            m.c[j + MARGINAL_REACH] += ratio * cos(RB_PI * w[0] * j) / MARGINAL_NODES;
    }
    for (int j = 1; j <= MARGINAL_REACH; j++)
        if (fabs(m.c[MARGINAL_REACH + j]) > 1e-17 * fabs(m.c[MARGINAL_REACH])) m.reach = j;
    double end = m.reach / 2.0 + (m.degree + 1) * m.knot / 2;
    rb_breaks quarters = rb_breaks_every(0.25);
    return overshoot(lattice_marginal_value, &m, -end, end, &quarters);
}

#define ORDER_ROUNDING 1e-11 /* transform errors below this are the quadrature's rounding */

/* |h^(f) - 1| at the origin (k = 0), else the geometric mean of |h^(k + f)| and |h^(k - f)|:
 * h^ is entire (the support is finite), so both sides have the order of its first Taylor
 * term at k, c f^L (1 +- a f + ...), and their mean cancels the +-a f that the larger side
 * alone keeps (bspline:n=6,prefilter=yes: (1 - f)^-7, slope 7.55 from f = 0.1, order 8 for 7).
 * CC's families: k = 0..3 along an axis. */
static double order_error(const void *ctx, int k, double freq)
{
    const weighed_nodes *t = ctx;
    double im, re = weighed_transform(t, k + freq, &im);
    if (k == 0) return hypot(re - 1, im);
    double lower_im, lower = weighed_transform(t, k - freq, &lower_im);
    return sqrt(hypot(re, im) * hypot(lower, lower_im));
}

/* A lattice family: the same at the dual lattice's points k = sum c_i dual_i, c in {-1, 0, 1}^3
 * (point 13 is 0), f along a direction in no knot plane of the lattice's splines (no
 * factor's zero order raised there). */
typedef struct {
    const lattice_grid *g;
    double dual[3][3];
} lattice_points;

static double lattice_order_error(const void *ctx, int k, double freq)
{
    const lattice_points *l = ctx;
    const double u[3] = {0.40824829046386, 0.57735026918963, 0.70710678118655}; /* (1, √2, √3)/√6 */
    double hi[3], lo[3];
    for (int a = 0; a < 3; a++) {
        double point = 0;
        for (int i = 0; i < 3; i++) point += (k / (int)pow(3, i) % 3 - 1) * l->dual[i][a];
        hi[a] = point + freq * u[a], lo[a] = point - freq * u[a];
    }
    double up = lattice_gain(l->g, hi);
    return k == 13 ? fabs(up - 1) : sqrt(fabs(up) * fabs(lattice_gain(l->g, lo)));
}

/* The order over the points 0..points-1 of error (k, f): the slope of log |error| between f and
 * f/2 as f halves from 0.1 while the error stays above rounding, rounded, the least of them. */
static double order_of(double (*error)(const void *, int, double), const void *ctx, int points)
{
    double order = INFINITY;
    for (int k = 0; k < points; k++) {
        double freq = 0.1, e = error(ctx, k, freq), slope = NAN;
        for (; freq > 1e-4 && e > ORDER_ROUNDING; freq /= 2) {
            double half = error(ctx, k, freq / 2);
            if (half <= ORDER_ROUNDING) break;
            slope = log2(e / half);
            e = half;
        }
        if (!isnan(slope)) order = fmin(order, round(slope));
    }
    return isinf(order) ? NAN : fmax(order, 0);
}

double rb_metrics_order(const rb_filter *f)
{
    if (lattice_family(f)) {
        lattice_points l;
        lattice_grid g;
        if (lattice_setup(NULL, f, 0, &g)) return NAN;
        l.g = &g;
        rb_lattice_dual_basis(g.kind, 1, l.dual);
        return order_of(lattice_order_error, &l, 27);
    }
    weighed_nodes t;
    double order = weighed_support(f, 1, &t) < 0 ? NAN : order_of(order_error, &t, 4);
    weighed_free(&t);
    return order;
}

/* A lattice family's metrics: S and P from its gain's sum over the Nyquist region on the
 * device and its energy; O from its marginal; the order. Not yet on a lattice: P_w and the
 * ripples (CC's lattice points), NAN. */
static int lattice_metrics(rb_metrics_ctx *ctx, const rb_filter *f, rb_metrics *m)
{
    lattice_grid g;
    int st = lattice_setup(ctx, f, LATTICE_ORDER, &g);
    if (!st) st = lattice_inband(ctx, f, &g, m);
    if (!st) m->energy = lattice_energy(&g), m->overshoot = lattice_overshoot(&g);
    lattice_free(&g);
    if (st) return st;
    m->ripple_postaliasing = NAN;
    m->ripple[0] = m->ripple[1] = m->ripple[2] = NAN;
    return RB_OK;
}

int rb_metrics_compute(rb_metrics_ctx *ctx, const rb_filter *f, rb_metrics *m)
{
    double *sx, *sw;
    int nodes, st;
    memset(m, 0, sizeof *m);
    if (lattice_family(f)) {
        st = lattice_metrics(ctx, f, m);
    } else {
        if ((nodes = rb_filter_nodes(f, 1, &sx, &sw)) < 0) {
            free(sx);
            free(sw);
            return rb_no_memory("quadrature nodes");
        }
        st = device_inband(ctx, f, sx, sw, nodes, m);
        free(sx);
        free(sw);
        if (!st) {
            m->energy = total_energy(f);
            m->overshoot = step_overshoot(f);
            m->ripple_postaliasing = rb_metrics_ripple_postaliasing(f, RB_RIPPLE_REACH);
        }
    }
    if (st) return st;
    m->places = use_fp64(ctx) ? RB_METRICS_PLACES : RB_METRICS_FLOAT_PLACES;
    m->smoothing = 1 - m->inband;
    m->postaliasing = m->energy - m->inband;
    m->order = rb_metrics_order(f);
    return RB_OK;
}

void rb_metrics_write_header(FILE *fp)
{
    rb_columns_write_header(fp, RB_TABLE_METRICS);
}

void rb_metrics_write_row(FILE *fp, const rb_filter *f, const char *sweep, const rb_metrics *m)
{
    rb_filter_write_columns(fp, f);
    fprintf(fp, ",%s,%s,", sweep, rb_family_name(f->family));
    rb_csv_number(fp, f->radius);
    fprintf(fp, ",%ld", rb_filter_taps(f));
    const int host = RB_METRICS_PLACES, device = m->places; /* the order is whole */
    const struct {
        double v;
        int places;
    } col[] = {{m->smoothing, device}, {m->postaliasing, device}, {m->ripple_postaliasing, host},
               {m->overshoot, host},   {m->ripple[0], device},    {m->ripple[1], device},
               {m->ripple[2], device}, {m->order, 0}};
    for (size_t i = 0; i < RB_COUNT(col); i++) {
        fputc(',', fp);
        if (!isnan(col[i].v)) rb_csv_rounded(fp, col[i].v, col[i].places); /* no order: empty */
    }
    fputc('\n', fp);
}

int rb_agrees_with_printed(double value, const char *printed)
{
    const char *dot = strchr(printed, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    return fabs(value - strtod(printed, NULL)) <= 0.5 * pow(10, -decimals) * (1 + 1e-9);
}

static int cubic_sp(rb_metrics_ctx *ctx, double B, double C, double *sp)
{
    double p[RB_MAX_PARAMS] = {B, C};
    rb_filter f = rb_filter_make(rb_family_find("cubic"), p);
    rb_metrics m;
    int st = rb_metrics_compute(ctx, &f, &m);
    sp[0] = m.smoothing;
    sp[1] = m.postaliasing;
    return st;
}

int rb_metrics_match_cubic(rb_metrics_ctx *ctx, double s, double p, double *B, double *C)
{
    /* steps and stopping rule at the precision of the device's sums: in float (no fp64) the
     * residuals stop near 1e-7, and a 1e-6 step would difference noise */
    const int fp64 = use_fp64(ctx);
    const double h = fp64 ? 1e-6 : 1e-3, tol = fp64 ? 1e-13 : 1e-6;
    double x[2] = {*B, *C};
    for (int it = 0; it < 30; it++) {
        double f0[2], fb[2], fc[2];
        int st;
        if ((st = cubic_sp(ctx, x[0], x[1], f0)) || (st = cubic_sp(ctx, x[0] + h, x[1], fb)) ||
            (st = cubic_sp(ctx, x[0], x[1] + h, fc)))
            return st;
        double r0 = f0[0] - s, r1 = f0[1] - p;
        if (fabs(r0) < tol && fabs(r1) < tol) {
            if (x[0] < 0 || x[0] > 1 || x[1] < 0 || x[1] > 1) break;
            *B = x[0], *C = x[1];
            return RB_OK;
        }
        /* Jacobian by forward differences; solve J d = -r */
        double a = (fb[0] - f0[0]) / h, b = (fc[0] - f0[0]) / h;
        double c = (fb[1] - f0[1]) / h, d = (fc[1] - f0[1]) / h, det = a * d - b * c;
        if (det == 0) break;
        x[0] -= (d * r0 - b * r1) / det;
        x[1] -= (a * r1 - c * r0) / det;
    }
    rb_error("no cubic in [0,1]^2 matches smoothing %g, postaliasing %g from (%g, %g)", s, p, *B, *C);
    return RB_ERR_RUNTIME;
}
