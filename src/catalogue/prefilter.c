#include "catalogue/prefilter.h"

#include "common.h"
#include "catalogue/catalogue.h" /* RB_MAX_POLES */

#include <stdlib.h>

/* The band of the system's matrix, a[0] on the diagonal and a[j] j off it: the product of the
 * monic factors x^-1 + t_k + x; and the gain g that makes the sampled kernel sum to 1. */
static double band_of_poles(const double *poles, int npoles, double *a)
{
    double full[2 * RB_MAX_POLES + 1] = {1}, gain = 1; /* coefficients of x^-K .. x^K */
    for (int k = 0; k < npoles; k++) {
        double z = poles[k], t = -(z + 1 / z), next[2 * RB_MAX_POLES + 1] = {0};
        for (int j = 0; j <= 2 * k; j++) {
            next[j] += full[j];
            next[j + 1] += t * full[j];
            next[j + 2] += full[j];
        }
        for (int j = 0; j <= 2 * k + 2; j++) full[j] = next[j];
        gain *= (1 - z) * (1 - z) / -z;
    }
    for (int j = 0; j <= npoles; j++) a[j] = full[npoles + j];
    return gain;
}

/* Row i of the system: the band a at columns i - K .. i + K (row[j + K] at column i + j);
 * columns outside the lattice drop out (zero edge) or add to the edge column (clamp). */
static void system_row(int i, int count, const double *a, int K, int clamp, double *row)
{
    for (int j = -K; j <= K; j++) row[j + K] = 0;
    for (int j = -K; j <= K; j++) {
        int col = i + j;
        if (col < 0 || col >= count) {
            if (!clamp) continue;
            col = col < 0 ? 0 : count - 1;
        }
        row[col - i + K] += a[j < 0 ? -j : j];
    }
}

/* One line of count values, stride apart. u: count rows of the eliminated matrix (diagonal and
 * K above it), y: the eliminated right side, x: the solution, in double. */
static void prefilter_line(float *s, long stride, int count, const double *a, int K, int clamp,
                           double gain, double *u, double *y, double *x)
{
    for (int i = 0; i < count; i++) { /* causal */
        double row[2 * RB_MAX_POLES + 1], rhs = gain * s[i * stride];
        system_row(i, count, a, K, clamp, row);
        for (int j = -K; j < 0; j++) {
            int col = i + j;
            if (col < 0) continue;
            double w = row[j + K] / u[col * (K + 1)];
            for (int k = 1; k <= K; k++) row[j + K + k] -= w * u[col * (K + 1) + k];
            rhs -= w * y[col];
        }
        for (int k = 0; k <= K; k++) u[i * (K + 1) + k] = row[K + k];
        y[i] = rhs;
    }
    for (int i = count - 1; i >= 0; i--) { /* anticausal */
        double c = y[i];
        for (int k = 1; k <= K && i + k < count; k++) c -= u[i * (K + 1) + k] * x[i + k];
        x[i] = c / u[i * (K + 1)];
        s[i * stride] = (float)x[i];
    }
}

int rb_prefilter(float *samples, const int n[3], const double *poles, int npoles, int clamp)
{
    double a[RB_MAX_POLES + 1], gain = band_of_poles(poles, npoles, a);
    int most = n[0] > n[1] ? (n[0] > n[2] ? n[0] : n[2]) : (n[1] > n[2] ? n[1] : n[2]);
    double *u = malloc((size_t)most * (npoles + 3) * sizeof *u);
    if (!u) return RB_ERR_RUNTIME;
    double *y = u + (size_t)most * (npoles + 1), *x = y + most;
    const long stride[3] = {1, n[0], (long)n[0] * n[1]};
    for (int axis = 0; axis < 3; axis++) {
        int v = (axis + 1) % 3, w = (axis + 2) % 3; /* the other two axes */
        for (int j = 0; j < n[w]; j++)
            for (int i = 0; i < n[v]; i++)
                prefilter_line(samples + i * stride[v] + j * stride[w], stride[axis], n[axis], a,
                               npoles, clamp, gain, u, y, x);
    }
    free(u);
    return RB_OK;
}
