/* Fourier transform of a catalogue filter by quadrature over its support (paper §5.2), shared
 * by the host reference and metrics.cl. Frequencies in cycles per sample; h^(0) = 1.
 * The quadrature nodes (x_q, w_q) cover the support with panels split at the filter's break
 * points; the host builds them. */
#ifndef RB_TRANSFORM_H
#define RB_TRANSFORM_H

#include "filters.h"

/* Separable filters: the 1D transform h_s^(f) = int h_s(x) e^{-i 2 pi f x} dx over nodes on
 * [-r, r], real and imaginary part (the latter 0 for even filters, kept for asymmetric ones).
 * Spherical filters: the radial transform h^(rho) = int 4 pi r^2 h_r(r) sin(2 pi rho r) /
 * (2 pi rho r) dr over nodes on [0, r]; imaginary part 0. */
RB_INLINE real rb_transform(const rb_filter *f, real freq, const RB_GLOBAL real *x,
                            const RB_GLOBAL real *w, int n, real *im)
{
    real re = 0, ims = 0, dh, dj;
    real omega = 2 * (real)RB_PI * freq;
    if (rb_family_symmetry(f->family) == RB_SPHERICAL) {
        for (int q = 0; q < n; q++) {
            real r = x[q];
            re += w[q] * 4 * (real)RB_PI * r * r * rb_filter_weight(f, r, &dh) *
                  rb_sinc_u(omega * r, &dj);
        }
    } else {
        for (int q = 0; q < n; q++) {
            real h = w[q] * rb_filter_weight(f, x[q], &dh);
            re += h * cos(omega * x[q]);
            ims -= h * sin(omega * x[q]);
        }
    }
    *im = ims;
    return re;
}

#endif
