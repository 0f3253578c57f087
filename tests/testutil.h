/* Helpers shared by the tests: an adaptive Simpson quadrature independent of src/catalogue/quad.c, and
 * opening the OpenCL device the tests run on (PoCL's CPU device in CI; no device = failure). */
#ifndef RB_TESTUTIL_H
#define RB_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "device/cl.h"
#include "config.h"
#include "catalogue/catalogue.h"
#include "jobs/reconstruction.h"

#define TU_PI 3.14159265358979323846

typedef double (*tu_fn)(double x, const void *ctx);

static double tu_simpson_step(tu_fn f, const void *ctx, double a, double b, double fa,
                              double fm, double fb, double whole, double tol, int depth)
{
    double m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
    double flm = f(lm, ctx), frm = f(rm, ctx);
    double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
    if (depth <= 0 || fabs(left + right - whole) <= 15 * tol)
        return left + right + (left + right - whole) / 15;
    return tu_simpson_step(f, ctx, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
           tu_simpson_step(f, ctx, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

/* Adaptive Simpson with Richardson correction on each unit of `piece` (break points). */
static inline double tu_integrate(tu_fn f, const void *ctx, double a, double b, double piece)
{
    double sum = 0;
    for (double lo = a; lo < b - 1e-15; lo += piece) {
        double hi = fmin(lo + piece, b), fa = f(lo, ctx), fb = f(hi, ctx);
        double fm = f((lo + hi) / 2, ctx);
        sum += tu_simpson_step(f, ctx, lo, hi, fa, fm, fb, (hi - lo) / 6 * (fa + 4 * fm + fb),
                               1e-13, 40);
    }
    return sum;
}

/* Tanh-sinh (double-exponential) quadrature over [a, b] of an integrand analytic inside it:
 * x = c + d tanh(pi/2 sinh t), t = k h, |t| <= 3.5 (beyond, the weights are below 1e-20 and
 * x rounds to an end), h halved until the sum moves by at most 1e-9 of int |f| (the error
 * then is near the square of that: the rule converges doubly exponentially). f is never
 * taken at a or b, so a jump or kink there costs nothing: cut the range at them. */
static inline double tu_integrate_smooth(tu_fn f, const void *ctx, double a, double b)
{
    const double tmax = 3.5;
    double c = (a + b) / 2, d = (b - a) / 2, h = 0.5, sum = 0, mass = 0, last = 0;
    for (int level = 0; level <= 12; level++, h /= 2) {
        /* level 0 takes every k h, later levels only the odd k (the even are the last's) */
        for (double t = level ? h : 0; t <= tmax; t += level ? 2 * h : h) {
            double u = TU_PI / 2 * sinh(t), x = tanh(u), w = TU_PI / 2 * cosh(t) / pow(cosh(u), 2);
            for (int side = t > 0 ? -1 : 1; side <= 1; side += 2) {
                double at = c + side * d * x;
                if (at <= a || at >= b) continue;
                double v = w * f(at, ctx);
                sum += v, mass += fabs(v);
            }
        }
        if (level > 1 && fabs(sum * h - last) <= 1e-9 * mass * h) return sum * h * d;
        last = sum * h;
    }
    return last * d;
}

/* Opens the test device (RECONBENCH_DEVICE or 0); fails the test when there is none. */
static inline void tu_open_device(rb_cl *cl)
{
    int index;
    assert_int_equal(rb_cl_device_index(NULL, &index), RB_OK);
    assert_int_equal(rb_cl_open(cl, index, rb_cl_kernels_dir(NULL)), RB_OK);
}

/* The filter of a spec that must parse. */
static inline rb_filter tu_filter(const char *spec)
{
    rb_filter f;
    assert_int_equal(rb_filter_parse(spec, &f), RB_OK);
    return f;
}

/* The volume of a spec that must parse and load; free it with rb_volume_free. */
static inline rb_volume tu_volume(const char *spec)
{
    rb_volume v;
    assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
    assert_int_equal(rb_volume_load(&v), RB_OK);
    return v;
}

/* The device of a test group, opened by tu_setup_device and closed by tu_teardown_device
 * (cmocka group fixtures). */
/* The reconstruction of v (loaded) by f (NULL: the exact signal); release it after use. */
static inline rb_reconstruction tu_reconstruction(const rb_volume *v, const rb_filter *f, int edge)
{
    rb_reconstruction r;
    assert_int_equal(rb_reconstruction_make(&r, v, f, edge), RB_OK);
    return r;
}

static rb_cl tu_cl;

static inline int tu_setup_device(void **state)
{
    (void)state;
    tu_open_device(&tu_cl);
    return 0;
}

static inline int tu_teardown_device(void **state)
{
    (void)state;
    rb_cl_close(&tu_cl);
    return 0;
}

/* The tolerance of a result the device computed in its real: fp64_tol where it is double
 * (cl_khr_fp64), float_tol where it is float (a device without fp64, or RECONBENCH_NO_FP64=1:
 * make test-fp32). */
static inline double tu_device_tol(double fp64_tol, double float_tol)
{
    return tu_cl.fp64 ? fp64_tol : float_tol;
}

/* |got - want| <= tol * scale, with a message naming what differs. */
static inline void tu_assert_close(double got, double want, double tol, double scale,
                                   const char *what)
{
    if (!(fabs(got - want) <= tol * scale)) {
        fail_msg("%s: got %.17g, want %.17g (tolerance %g x %g)", what, got, want, tol, scale);
    }
}

#endif
