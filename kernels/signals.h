/* The analytic test signals (paper §6.1, SPEC §5), shared by host and kernels: the truth that
 * volumes are sampled from and that reconstructions are measured against. */
#ifndef RB_SIGNALS_H
#define RB_SIGNALS_H

#include "rb_shim.h"

/* Marschner–Lobb signal and its exact gradient (world units):
 * rho = (1 - sin(pi z/2) + alpha (1 + cos(2 pi fm cos(pi r/2)))) / (2 (1 + alpha)),
 * r = sqrt(x^2 + y^2). */
RB_INLINE real rb_ml_value(real x, real y, real z, real fm, real alpha, real *grad)
{
    real hpi = (real)RB_PI / 2, scale = 1 / (2 * (1 + alpha));
    real r = sqrt(x * x + y * y);
    real phase = 2 * (real)RB_PI * fm * cos(hpi * r);
    /* d rho_r/dr = sin(phase) 2 pi fm (pi/2) sin(pi r/2); divided by r for the x, y parts,
     * with sin(pi r/2)/r -> pi/2 at the axis. */
    real sin_over_r = r > (real)1e-6 ? sin(hpi * r) / r : hpi;
    real radial = alpha * sin(phase) * 2 * (real)RB_PI * fm * hpi * sin_over_r;
    grad[0] = scale * radial * x;
    grad[1] = scale * radial * y;
    grad[2] = -scale * hpi * cos(hpi * z);
    return scale * (1 - sin(hpi * z) + alpha * (1 + cos(phase)));
}

/* Solid cube of the given side centred at the origin: 1 inside, 0 outside (Figure 8).
 * Its gradient is zero wherever it is defined. */
RB_INLINE real rb_cube_value(real x, real y, real z, real side, real *grad)
{
    real h = side / 2;
    grad[0] = grad[1] = grad[2] = 0;
    return (fabs(x) < h && fabs(y) < h && fabs(z) < h) ? 1 : 0;
}

#define RB_SIGNAL_ML 0   /* params: fm, alpha */
#define RB_SIGNAL_CUBE 1 /* params: side */

/* The analytic signal of a volume kind, value and gradient (world units). */
RB_INLINE real rb_signal_value(int kind, real p0, real p1, real x, real y, real z, real *grad)
{
    if (kind == RB_SIGNAL_CUBE) return rb_cube_value(x, y, z, p0, grad);
    return rb_ml_value(x, y, z, p0, p1, grad);
}

#endif
