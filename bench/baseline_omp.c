/* The OpenMP baselines (issue 8, issue 15, SPEC §11), timed in the rounds of `reconbench time
 * --baseline` (protocol: src/study/baseline.h) on the same seeded points of the same ml volume
 * as the kernels; gcc -O3 -march=native -fopenmp, all cores, wall clock per run.
 *
 *   openmp        the straightforward loop: the shared host reconstruction (kernels/
 *                 reconstruct.h, double, any filter) over the points, `omp parallel for`;
 *   openmp-float  the like-for-like loop a C programmer who cared would ship: float, one loop
 *                 per family with its taps fixed (tent 2, BC cubics 4, wsinc:r=4 8 an axis),
 *                 weights once per axis as polynomials of the fraction (the windowed sinc's by
 *                 angle addition from one sine and cosine an axis), the separable contraction
 *                 x then y then z, a zero border so that no tap is tested, and
 *                 `omp parallel for simd` across points. Other filters it declines.
 *
 * Each prepared openmp-float job is checked against the double loop at its first 4096 points
 * (values and gradients within 2e-4 of max(1, |double|)); a larger difference is an error. */
#include "common.h"
#include "catalogue/catalogue.h"
#include "jobs/probe.h"
#include "jobs/reconstruction.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_JOBS 64
#define CHECK_POINTS 4096
#define TOLERANCE 2e-4

/* The float loop's filter and lattice: the samples inside a zero border of `pad` samples. */
typedef struct {
    float inner[4], outer[4]; /* BC cubic: the pieces on |t| < 1 and 1 <= |t| < 2, c0..c3 */
    float norm;               /* wsinc */
    int pad, m[3];
    float *padded;
    float origin[3], inv_spacing[3];
} fast_lattice;

/* Weights w[t] and derivatives dw[t] of the taps floor(u) - N/2 + 1 + t at fraction f. */
static inline void tent_weights(const fast_lattice *l, float f, float *w, float *dw)
{
    (void)l;
    w[0] = 1 - f, w[1] = f;
    dw[0] = -1, dw[1] = 1;
}

static inline float cubic_piece(const float *c, float t, float *d)
{
    *d = (3 * c[3] * t + 2 * c[2]) * t + c[1];
    return ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
}

/* Tap distances 1 + f, f, 1 - f, 2 - f; the last two on the negative side (derivative sign). */
static inline void cubic_weights(const fast_lattice *l, float f, float *w, float *dw)
{
    w[0] = cubic_piece(l->outer, 1 + f, &dw[0]);
    w[1] = cubic_piece(l->inner, f, &dw[1]);
    w[2] = cubic_piece(l->inner, 1 - f, &dw[2]);
    w[3] = cubic_piece(l->outer, 2 - f, &dw[3]);
    dw[2] = -dw[2], dw[3] = -dw[3];
}

/* wsinc:r=4: h(x) = (1 + cos(pi x/4)) sin(pi x)/(pi x) at x = f + 3 - t. The sine and cosine
 * of pi x are +-those of pi e, e = f or f - 1 (the one in [-1/2, 1/2): near the tap at distance
 * 0 the sinc's derivative cancels, and pi f near pi would lose its digits); the window's
 * cosine and sine come by angle addition. The series near 0 as in kernels/profiles.h. */
static inline void wsinc4_weights(const fast_lattice *l, float f, float *w, float *dw)
{
    static const float c8[8] = {-0.70710678f, 0, 0.70710678f, 1, 0.70710678f, 0, -0.70710678f, -1};
    static const float s8[8] = {0.70710678f, 1, 0.70710678f, 0, -0.70710678f, -1, -0.70710678f, 0};
    const float pi = 3.14159265f;
    int half = f >= 0.5f;
    float e = f - half, se = sinf(pi * e), ce = cosf(pi * e);
    float sq = sinf(pi * f / 4), cq = cosf(pi * f / 4);
    for (int t = 0; t < 8; t++) {
        float x = f + 3 - t, sign = ((3 - t + half) & 1) ? -1.0f : 1.0f; /* (-1)^(x - e) */
        float window = 1 + cq * c8[t] - sq * s8[t], dwindow = -pi / 4 * (sq * c8[t] + cq * s8[t]);
        float u = pi * x, u2 = u * u;
        int near = fabsf(u) < 0.1f;
        float sinc = near ? 1 - u2 / 6 * (1 - u2 / 20) : sign * se / u;
        float dsinc = pi * (near ? u * (-1.0f / 3 + u2 / 30) : sign * (ce * u - se) / u2);
        w[t] = l->norm * window * sinc;
        dw[t] = l->norm * (dwindow * sinc + window * dsinc);
    }
}

/* One point: value (and gradient, world units) by the separable contraction of N^3 taps. */
#define FAST_POINT(N, WEIGHTS, VALUE_ONLY)                                                     \
    do {                                                                                       \
        float w[3][N], dw[3][N];                                                               \
        int k[3];                                                                              \
        for (int a = 0; a < 3; a++) {                                                          \
            float u = (xyz[3 * i + a] - l->origin[a]) * l->inv_spacing[a], fl = floorf(u);     \
            k[a] = (int)fl - (N / 2 - 1) + l->pad;                                             \
            WEIGHTS(l, u - fl, w[a], dw[a]);                                                   \
        }                                                                                      \
        const float *base = l->padded + ((long)k[2] * l->m[1] + k[1]) * l->m[0] + k[0];       \
        float v = 0, gx = 0, gy = 0, gz = 0;                                                   \
        for (int c = 0; c < N; c++) {                                                          \
            float vy = 0, dxy = 0, dyy = 0;                                                    \
            for (int b = 0; b < N; b++) {                                                      \
                const float *row = base + ((long)c * l->m[1] + b) * l->m[0];                   \
                float sx = 0, sdx = 0;                                                         \
                for (int t = 0; t < N; t++) {                                                  \
                    sx += row[t] * w[0][t];                                                    \
                    if (!VALUE_ONLY) sdx += row[t] * dw[0][t];                                 \
                }                                                                              \
                vy += w[1][b] * sx;                                                            \
                if (!VALUE_ONLY) dxy += w[1][b] * sdx, dyy += dw[1][b] * sx;                   \
            }                                                                                  \
            v += w[2][c] * vy;                                                                 \
            if (!VALUE_ONLY) gx += w[2][c] * dxy, gy += w[2][c] * dyy, gz += dw[2][c] * vy;    \
        }                                                                                      \
        if (VALUE_ONLY) {                                                                      \
            out[i] = v;                                                                        \
        } else {                                                                               \
            out[4 * i] = v, out[4 * i + 1] = gx * l->inv_spacing[0];                           \
            out[4 * i + 2] = gy * l->inv_spacing[1], out[4 * i + 3] = gz * l->inv_spacing[2];  \
        }                                                                                      \
    } while (0)

#define FAST_PROBE(name, N, WEIGHTS)                                                           \
    static void name(const fast_lattice *l, const float *xyz, long n, int value_only,          \
                     float *out)                                                               \
    {                                                                                          \
        if (value_only) {                                                                      \
            _Pragma("omp parallel for simd schedule(static)")                                  \
            for (long i = 0; i < n; i++) FAST_POINT(N, WEIGHTS, 1);                            \
        } else {                                                                               \
            _Pragma("omp parallel for simd schedule(static)")                                  \
            for (long i = 0; i < n; i++) FAST_POINT(N, WEIGHTS, 0);                            \
        }                                                                                      \
    }
FAST_PROBE(probe_tent, 2, tent_weights)
FAST_PROBE(probe_cubic, 4, cubic_weights)
FAST_PROBE(probe_wsinc4, 8, wsinc4_weights)

typedef void (*fast_probe_fn)(const fast_lattice *, const float *, long, int, float *);

/* The float loop of a filter, or NULL (declined): tent, any BC cubic (bspline:n=3 too), wsinc:r=4. */
static fast_probe_fn fast_loop(const rb_filter *f, fast_lattice *l)
{
    const char *family = rb_family_name(f->family);
    if (strcmp(family, "tent") == 0) return l->pad = 2, probe_tent;
    if (strcmp(family, "wsinc") == 0 && f->p[0] == 4) return l->pad = 5, l->norm = (float)f->norm, probe_wsinc4;
    /* the cubic B-spline, bspline:n=3 plain, is the BC cubic (1, 0) */
    int cubic_bspline = strcmp(family, "bspline") == 0 && f->p[0] == 3 && f->p[1] == 0 && f->p[2] == 0;
    if (strcmp(family, "cubic") != 0 && !cubic_bspline) return NULL;
    double B = cubic_bspline ? 1 : f->p[0], C = cubic_bspline ? 0 : f->p[1];
    const double inner[4] = {6 - 2 * B, 0, -18 + 12 * B + 6 * C, 12 - 9 * B - 6 * C};
    const double outer[4] = {8 * B + 24 * C, -12 * B - 48 * C, 6 * B + 30 * C, -B - 6 * C};
    for (int c = 0; c < 4; c++)
        l->inner[c] = (float)(f->norm * inner[c] / 6), l->outer[c] = (float)(f->norm * outer[c] / 6);
    l->pad = 3;
    return probe_cubic;
}

/* The volume's samples inside a zero border of l->pad, and its world mapping. */
static int pad_lattice(const rb_volume *v, fast_lattice *l)
{
    for (int a = 0; a < 3; a++) {
        l->m[a] = v->n[a] + 2 * l->pad;
        l->origin[a] = (float)v->origin[a], l->inv_spacing[a] = (float)(1 / v->spacing[a]);
    }
    l->padded = calloc((size_t)l->m[0] * l->m[1] * l->m[2], sizeof(float));
    if (!l->padded) return rb_no_memory("the padded lattice");
    for (int z = 0; z < v->n[2]; z++)
        for (int y = 0; y < v->n[1]; y++)
            memcpy(l->padded + (((long)z + l->pad) * l->m[1] + y + l->pad) * l->m[0] + l->pad,
                   v->samples + ((long)z * v->n[1] + y) * v->n[0], v->n[0] * sizeof(float));
    return RB_OK;
}

/* A prepared job. */
typedef struct {
    int value_only;
    long n;
    double *xyz;       /* the seeded points, double for the double loop */
    float *xyz_float;  /* and float for the float loop */
    float *out;
    rb_reconstruction recon; /* openmp */
    fast_probe_fn fast;      /* openmp-float */
    fast_lattice lattice;
} job;

static void release_job(job *j)
{
    rb_reconstruction_release(&j->recon);
    free(j->xyz), free(j->xyz_float), free(j->out), free(j->lattice.padded);
    memset(j, 0, sizeof *j);
}

static void run_double(const job *j)
{
#pragma omp parallel for schedule(static)
    for (long i = 0; i < j->n; i++) {
        double g[3];
        float *o = j->out + (j->value_only ? i : 4 * i);
        o[0] = (float)rb_reconstruction_at(&j->recon, j->xyz + 3 * i, j->value_only ? NULL : g);
        if (!j->value_only)
            for (int a = 0; a < 3; a++) o[1 + a] = (float)g[a];
    }
}

static void run_job(const job *j)
{
    if (j->fast) j->fast(&j->lattice, j->xyz_float, j->n, j->value_only, j->out);
    else run_double(j);
}

/* The float loop against the double one at the first points: the largest difference, scaled. */
static double check_fast(const job *j)
{
    job d = *j;
    d.fast = NULL, d.n = j->n < CHECK_POINTS ? j->n : CHECK_POINTS;
    int per = j->value_only ? 1 : 4;
    float *reference = malloc((size_t)d.n * per * sizeof(float));
    double worst = INFINITY;
    if (!reference) return worst;
    d.out = reference;
    run_double(&d);
    run_job(j);
    worst = 0;
    for (long i = 0; i < d.n * per; i++) {
        double e = fabs(j->out[i] - reference[i]) / fmax(1, fabs(reference[i]));
        worst = e > worst ? e : worst;
    }
    free(reference);
    return worst;
}

/* `prepare IMPL JOB SPEC POINTS`: writes the answer line. */
static void prepare(const rb_volume *v, const char *line, job *jobs, int *count)
{
    char impl[64], name[64], spec[256];
    long n;
    rb_filter f;
    if (sscanf(line, "prepare %63s %63s %255s %ld", impl, name, spec, &n) != 4 || n < 1 ||
        (strcmp(name, "probe") && strcmp(name, "probe-value")) ||
        (strcmp(impl, "openmp") && strcmp(impl, "openmp-float"))) {
        printf("error bad request '%s'\n", line);
        return;
    }
    if (*count == MAX_JOBS || rb_filter_parse(spec, &f)) {
        printf("error cannot prepare %s (at most %d jobs, a valid filter spec)\n", spec, MAX_JOBS);
        return;
    }
    job *j = &jobs[*count];
    memset(j, 0, sizeof *j);
    j->value_only = strcmp(name, "probe-value") == 0, j->n = n;
    int fast = strcmp(impl, "openmp-float") == 0;
    if (fast && !(j->fast = fast_loop(&f, &j->lattice))) {
        printf("declined no float loop for %s (tent, the BC cubics and wsinc:r=4 have one)\n", spec);
        return;
    }
    j->xyz = rb_probe_random_points((size_t)n, 1);
    j->xyz_float = malloc((size_t)n * 3 * sizeof(float));
    j->out = malloc((size_t)n * 4 * sizeof(float));
    if (!j->xyz || !j->xyz_float || !j->out || rb_reconstruction_make(&j->recon, v, &f, RB_EDGE_ZERO) ||
        (fast && pad_lattice(v, &j->lattice))) {
        printf("error cannot set up %s %s at %ld points\n", impl, spec, n);
        release_job(j);
        return;
    }
    for (long i = 0; i < 3 * n; i++) j->xyz_float[i] = (float)j->xyz[i];
    double worst = fast ? check_fast(j) : 0;
    if (!(worst <= TOLERANCE)) {
        printf("error %s %s %s differs from the double loop by %.3g (allowed %g)\n", impl, name,
               spec, worst, TOLERANCE);
        release_job(j);
        return;
    }
    fprintf(stderr, "baseline-omp: %s %s %s ready (%d threads; within %.2g of the double loop)\n",
            impl, name, spec, omp_get_max_threads(), worst);
    printf("ready %d\n", (*count)++);
}

int main(int argc, char **argv)
{
    (void)argv;
    if (argc != 1) {
        fputs("usage: baseline-omp (run by `reconbench time --baseline`, protocol in "
              "src/study/baseline.h)\n", stderr);
        return RB_ERR_INPUT;
    }
    rb_volume v;
    static job jobs[MAX_JOBS];
    int count = 0;
    char line[1024];
    if (rb_volume_parse("ml", &v) || rb_volume_load(&v)) return RB_ERR_RUNTIME;
    printf("implementations openmp openmp-float\n");
    fflush(stdout);
    while (fgets(line, sizeof line, stdin)) {
        line[strcspn(line, "\n")] = '\0';
        int id;
        if (strncmp(line, "prepare ", 8) == 0) {
            prepare(&v, line, jobs, &count);
        } else if (sscanf(line, "run %d", &id) == 1 && id >= 0 && id < count) {
            double t0 = omp_get_wtime();
            run_job(&jobs[id]);
            printf("ms %.17g\n", (omp_get_wtime() - t0) * 1e3);
        } else {
            printf("error bad request '%s'\n", line);
        }
        fflush(stdout);
    }
    for (int i = 0; i < count; i++) release_job(&jobs[i]);
    rb_volume_free(&v);
    return RB_OK;
}
