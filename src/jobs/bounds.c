#include "jobs/bounds.h"

#include "common.h"
#include "kernels/reconstruct.h" /* edge modes */

#include <math.h>
#include <stdlib.h>

/* The sums are sampled at offsets 1/1024 apart over [0, 1) for a separable filter's 1D
 * sums, and 1/32 apart over [0, 1/2]^3 for a spherical or lattice one (its sums are periodic
 * and even in each axis: so are the CC, BCC and FCC lattices). Each sampled extreme is widened by twice the largest change between
 * neighbouring samples, more than a smooth sum can move between them. */
#define GRID_1D 1024
#define GRID_3D 17

enum { ABS, SUM, GRAD_ABS, GRAD_SUM, QUANTITIES };

typedef struct {
    double lo[QUANTITIES], hi[QUANTITIES], step[QUANTITIES];
} extremes;

static extremes extremes_of(const double *q, const int *neighbour, int count)
{
    extremes e;
    for (int k = 0; k < QUANTITIES; k++) {
        e.lo[k] = INFINITY, e.hi[k] = -INFINITY, e.step[k] = 0;
        for (int i = 0; i < count; i++) {
            double x = q[i * QUANTITIES + k];
            e.lo[k] = fmin(e.lo[k], x), e.hi[k] = fmax(e.hi[k], x);
            for (int n = 0; n < 3; n++)
                if (neighbour[3 * i + n] >= 0)
                    e.step[k] = fmax(e.step[k], fabs(x - q[neighbour[3 * i + n] * QUANTITIES + k]));
        }
        e.lo[k] -= 2 * e.step[k], e.hi[k] += 2 * e.step[k];
    }
    return e;
}

/* 1D: sum |w|, sum w, sum |w'|, sum w' at each offset. */
static extremes separable_sums(const rb_filter *f)
{
    double q[GRID_1D * QUANTITIES];
    int neighbour[3 * GRID_1D];
    int reach = (int)ceil(f->radius) + 1;
    for (int j = 0; j < GRID_1D; j++) {
        double u = (double)j / GRID_1D, *s = &q[j * QUANTITIES];
        s[ABS] = s[SUM] = s[GRAD_ABS] = s[GRAD_SUM] = 0;
        for (int k = -reach; k <= reach; k++) {
            double dw, w = rb_filter_weight(f, u - k, &dw);
            s[ABS] += fabs(w), s[SUM] += w, s[GRAD_ABS] += fabs(dw), s[GRAD_SUM] += dw;
        }
        neighbour[3 * j] = (j + 1) % GRID_1D, neighbour[3 * j + 1] = neighbour[3 * j + 2] = -1;
    }
    return extremes_of(q, neighbour, GRID_1D);
}

/* The 3D filter's weight at offset e from a sample and its gradient (spherical: h_r'(r) e / r,
 * zero at the centre where h_r'(0) = 0); 0 beyond the support. */
static double weight3(const rb_filter *f, const double e[3], double grad[3])
{
    if (rb_family_symmetry(f->family) == RB_BOX) return rb_box_weight(f, e[0], e[1], e[2], grad);
    double r2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2], r = sqrt(r2), dw;
    grad[0] = grad[1] = grad[2] = 0;
    if (r2 >= f->radius * f->radius) return 0;
    double w = rb_filter_weight(f, r, &dw);
    for (int a = 0; a < 3 && r > 0; a++) grad[a] = dw * e[a] / r;
    return w;
}

/* 3D (spherical, and lattice filters over every coset of their lattice): sum |h|, sum h,
 * sum |grad h| (bounds |e . grad h|), |sum grad h|. */
static extremes sums_3d(const rb_filter *f)
{
    enum { POINTS = GRID_3D * GRID_3D * GRID_3D };
    double q[POINTS * QUANTITIES];
    int neighbour[3 * POINTS];
    int reach = (int)ceil(f->radius) + 1, kind = rb_family_lattice(f->family);
    double spacing = 0.5 / (GRID_3D - 1);
    for (int g = 0; g < POINTS; g++) {
        int c[3] = {g % GRID_3D, g / GRID_3D % GRID_3D, g / (GRID_3D * GRID_3D)};
        double *s = &q[g * QUANTITIES], grad[3] = {0, 0, 0};
        s[ABS] = s[SUM] = s[GRAD_ABS] = 0;
        for (int coset = 0; coset < rb_lattice_cosets(kind); coset++)
            for (int kz = -reach; kz <= reach; kz++)
                for (int ky = -reach; ky <= reach; ky++)
                    for (int kx = -reach; kx <= reach; kx++) {
                        double k[3] = {kx, ky, kz}, e[3], dh[3];
                        for (int a = 0; a < 3; a++)
                            e[a] = c[a] * spacing - k[a] - rb_coset_offset(kind, coset, a);
                        double w = weight3(f, e, dh);
                        s[ABS] += fabs(w), s[SUM] += w;
                        s[GRAD_ABS] += sqrt(dh[0] * dh[0] + dh[1] * dh[1] + dh[2] * dh[2]);
                        for (int a = 0; a < 3; a++) grad[a] += dh[a];
                    }
        s[GRAD_SUM] = sqrt(grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
        for (int a = 0, step = 1; a < 3; a++, step *= GRID_3D)
            neighbour[3 * g + a] = c[a] + 1 < GRID_3D ? g + step : -1;
    }
    return extremes_of(q, neighbour, POINTS);
}

/* Product of the intervals [lo, hi] taken three times over independent offsets. */
static void cube_interval(double lo, double hi, double *out_lo, double *out_hi)
{
    double a = lo, b = hi;
    for (int i = 1; i < 3; i++) {
        double c[4] = {a * lo, a * hi, b * lo, b * hi};
        a = b = c[0];
        for (int j = 1; j < 4; j++) a = fmin(a, c[j]), b = fmax(b, c[j]);
    }
    *out_lo = a, *out_hi = b;
}

void rb_filter_tap_sums(const rb_filter *f, rb_tap_sums *out)
{
    if (rb_family_symmetry(f->family) != RB_SEPARABLE) {
        extremes e = sums_3d(f);
        *out = (rb_tap_sums){e.hi[ABS], e.lo[SUM], e.hi[SUM], e.hi[GRAD_ABS], e.hi[GRAD_SUM]};
        return;
    }
    /* h = w(x) w(y) w(z): the value sums are products of 1D sums over independent offsets;
     * e . grad h = e_x w'ww + e_y ww'w + e_z www', and |e_x| + |e_y| + |e_z| <= sqrt 3 */
    extremes e = separable_sums(f);
    double a = e.hi[ABS], p = fmax(fabs(e.lo[SUM]), fabs(e.hi[SUM]));
    double dp = fmax(fabs(e.lo[GRAD_SUM]), fabs(e.hi[GRAD_SUM]));
    out->abs_max = a * a * a;
    cube_interval(e.lo[SUM], e.hi[SUM], &out->sum_lo, &out->sum_hi);
    out->grad_abs_max = sqrt(3.0) * e.hi[GRAD_ABS] * a * a;
    out->grad_sum_max = sqrt(3.0) * dp * p * p;
}

typedef struct {
    double lo, hi;
} range;

static void include(range *r, double x)
{
    if (!isfinite(x)) r->lo = -INFINITY, r->hi = INFINITY;
    else if (x < r->lo) r->lo = x;
    else if (x > r->hi) r->hi = x;
}

/* The range of the samples each brick owns: sample i of a coset at lattice position i + its
 * offset is in brick floor((i + offset + 1/2) / size) (the last brick holds offsets past n). */
static void own_ranges(const rb_volume *v, const rb_bricks *b, range *own)
{
    size_t count = (size_t)b->count[0] * b->count[1] * b->count[2];
    for (size_t i = 0; i < count; i++) own[i] = (range){INFINITY, -INFINITY};
    size_t grid = (size_t)v->n[0] * v->n[1] * v->n[2], samples = rb_volume_count(v);
    for (size_t i = 0; i < samples; i++) {
        size_t at = i % grid, brick = 0;
        size_t index[3] = {at % v->n[0], at / v->n[0] % v->n[1], at / ((size_t)v->n[0] * v->n[1])};
        for (int a = 2; a >= 0; a--) {
            int j = (int)floor((index[a] + rb_coset_offset(v->lattice_kind, (int)(i / grid), a) + 0.5) / b->size);
            brick = brick * b->count[a] + (size_t)(j < b->count[a] ? j : b->count[a] - 1);
        }
        float s = v->samples[i];
        if (own[brick].lo > own[brick].hi) own[brick] = (range){s, s};
        include(&own[brick], s);
    }
}

/* Bricks along one axis whose samples reach brick j of a filter with support [c - r, c + r]:
 * the taps k with |u - k - c| < r for some u in [j size - 1/2, (j + 1) size - 1/2] (a lattice
 * filter's cosets lie up to 1/2 beyond their index: r + 1/2); *outside when some of them lie
 * beyond the lattice. */
static void reach(int j, int size, int n, const rb_filter *f, int *first, int *last,
                  int *outside)
{
    double r = f->radius + (rb_family_symmetry(f->family) == RB_BOX) * 0.5, c = f->center;
    int kmin = (int)floor(j * size - 0.5 - c - r), kmax = (int)ceil((j + 1) * size - 0.5 - c + r);
    *outside = kmin < 0 || kmax > n - 1;
    *first = (kmin < 0 ? 0 : kmin) / size;
    *last = (kmax > n - 1 ? n - 1 : kmax) / size;
}

/* f = c P + sum_k (s_k - c) h_k with c the middle and d the half-width of the samples'
 * range, so f lies in c [P_lo, P_hi] widened by d A, and its slope along e is at most
 * d sum |e . grad h| + |c| |e . grad P|; plus a margin for the device's float sums. */
static void brick_bound(range s, const rb_tap_sums *t, float *out)
{
    if (!isfinite(s.lo) || !isfinite(s.hi)) {
        out[0] = -INFINITY, out[1] = INFINITY, out[2] = INFINITY, out[3] = 0;
        return;
    }
    double c = (s.lo + s.hi) / 2, d = (s.hi - s.lo) / 2;
    double spread = d * t->abs_max + 1e-4 * fmax(fabs(s.lo), fabs(s.hi)) * t->abs_max + 1e-30;
    double slope = d * t->grad_abs_max + fabs(c) * t->grad_sum_max;
    out[0] = nextafterf((float)(fmin(c * t->sum_lo, c * t->sum_hi) - spread), -INFINITY);
    out[1] = nextafterf((float)(fmax(c * t->sum_lo, c * t->sum_hi) + spread), INFINITY);
    out[2] = nextafterf((float)(slope * (1 + 1e-4) + 1e-30), INFINITY);
    out[3] = 0;
}

int rb_bricks_build(const rb_volume *v, const rb_filter *f, int edge, int size, rb_bricks *b)
{
    *b = (rb_bricks){.size = size};
    for (int a = 0; a < 3; a++) b->count[a] = v->n[a] / size + 1; /* u + 1/2 up to n */
    size_t count = (size_t)b->count[0] * b->count[1] * b->count[2];
    range *own = malloc(count * sizeof *own);
    b->bound = malloc(4 * count * sizeof *b->bound);
    if (!own || !b->bound) {
        free(own);
        rb_bricks_free(b);
        rb_error("out of memory for %zu bricks", count);
        return RB_ERR_RUNTIME;
    }
    rb_tap_sums t;
    rb_filter_tap_sums(f, &t);
    own_ranges(v, b, own);
    for (int z = 0; z < b->count[2]; z++)
        for (int y = 0; y < b->count[1]; y++)
            for (int x = 0; x < b->count[0]; x++) {
                int lo[3], hi[3], out[3], j[3] = {x, y, z};
                for (int a = 0; a < 3; a++)
                    reach(j[a], size, v->n[a], f, &lo[a], &hi[a], &out[a]);
                range r = {INFINITY, -INFINITY};
                if (edge == RB_EDGE_ZERO && (out[0] || out[1] || out[2])) r = (range){0, 0};
                for (int bz = lo[2]; bz <= hi[2]; bz++)
                    for (int by = lo[1]; by <= hi[1]; by++)
                        for (int bx = lo[0]; bx <= hi[0]; bx++) {
                            range o = own[((size_t)bz * b->count[1] + by) * b->count[0] + bx];
                            if (o.lo > o.hi) continue; /* owns no sample */
                            if (r.lo > r.hi) r = o;
                            include(&r, o.lo), include(&r, o.hi);
                        }
                brick_bound(r, &t, &b->bound[4 * (((size_t)z * b->count[1] + y) * b->count[0] + x)]);
            }
    free(own);
    return RB_OK;
}

void rb_bricks_free(rb_bricks *b)
{
    free(b->bound);
    b->bound = NULL;
}
