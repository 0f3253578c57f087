/* The catalogue's profiles (paper §4, SPEC §3), written once for a value type RB_T with
 * comparison type RB_MASK: filters.h includes this file for real (the host's double, the
 * device's float) and, in kernels, again for the device's vector realv, so the kernels can
 * evaluate a row of taps at once. Hence no branches on the abscissa: every case is a ?:
 * selection, which C and OpenCL C apply to scalars and OpenCL C lane by lane to vectors
 * (a branch on a parameter, the same for every lane, is fine). No include guard.
 *
 * Each profile returns the unnormalised 1D profile h_s(x) of a separable filter, or the
 * radial profile h_r(r), r >= 0, of a spherical one, and stores its derivative in *dh.
 * Profiles are zero at and beyond their radius. */

/* Trilinear (§4.1): (1 - |x|) on |x| < 1. Unit integral already. */
RB_PROFILE(RB_T) rb_profile_tent(RB_T x, const rb_filter *f, RB_T *dh)
{
    (void)f;
    RB_T a = fabs(x);
    *dh = a < 1 ? -RB_SIGN(x) : 0;
    return a < 1 ? 1 - a : 0;
}

/* Mitchell–Netravali cubic (§4.1) of parameters B, C; the 1/6 applies to both pieces
 * (SPEC §3), which is the only reading that is continuous and of unit integral. */
RB_PROFILE(RB_T) rb_cubic_bc(RB_T x, real B, real C, RB_T *dh)
{
    RB_T a = fabs(x);
    RB_T c3 = a < 1 ? (RB_T)(12 - 9 * B - 6 * C) : (RB_T)(-B - 6 * C);
    RB_T c2 = a < 1 ? (RB_T)(-18 + 12 * B + 6 * C) : (RB_T)(6 * B + 30 * C);
    RB_T c1 = a < 1 ? (RB_T)0 : (RB_T)(-12 * B - 48 * C);
    RB_T c0 = a < 1 ? (RB_T)(6 - 2 * B) : (RB_T)(8 * B + 24 * C);
    *dh = a < 2 ? RB_SIGN(x) * ((3 * c3 * a + 2 * c2) * a + c1) / 6 : 0;
    return a < 2 ? (((c3 * a + c2) * a + c1) * a + c0) / 6 : 0;
}

/* The BC-family cubic, p = {B, C}. */
RB_PROFILE(RB_T) rb_profile_cubic(RB_T x, const rb_filter *f, RB_T *dh)
{
    return rb_cubic_bc(x, f->p[0], f->p[1], dh);
}

/* Truncated Gaussian (§4.1), p = {sigma, x_m}. */
RB_PROFILE(RB_T) rb_profile_gauss(RB_T x, const rb_filter *f, RB_T *dh)
{
    real sigma = f->p[0], xm = f->p[1];
    RB_T g = exp(-x * x / (2 * sigma * sigma));
    *dh = fabs(x) < xm ? -x / (sigma * sigma) * g : 0;
    return fabs(x) < xm ? g : 0;
}

/* Cosine bell (§4.1), p = {x_m}: 1 + cos(pi x / x_m). Also the radial profile of the rotated
 * cosine bell (§4.2). */
RB_PROFILE(RB_T) rb_profile_cosbell(RB_T x, const rb_filter *f, RB_T *dh)
{
    real xm = f->p[0], k = (real)RB_PI / xm;
    RB_T c, s = RB_SINCOS(k * x, &c);
    *dh = fabs(x) < xm ? -k * s : 0;
    return fabs(x) < xm ? 1 + c : 0;
}

/* sin(u)/u and its derivative; the series (truncated after u^8) near 0, where the quotient
 * cancels (and the closed form divides by a safe 1 instead). */
RB_PROFILE(RB_T) rb_sinc_u(RB_T u, RB_T *d)
{
    RB_T u2 = u * u, near = fabs(u) < (real)RB_SERIES_LIMIT ? (RB_T)1 : (RB_T)0;
    RB_T v = near != 0 ? (RB_T)1 : u, c, s = RB_SINCOS(v, &c);
    *d = near != 0 ? u * (-(real)1 / 3 + u2 * ((real)1 / 30 - u2 * ((real)1 / 840 - u2 / 45360)))
                   : (v * c - s) / (v * v);
    return near != 0 ? 1 - u2 / 6 * (1 - u2 / 20 * (1 - u2 / 42 * (1 - u2 / 72))) : s / v;
}

/* Cosine-windowed sinc (§4.1), p = {x_m}: (1 + cos(pi x/x_m)) sinc(4x/x_m), literally as
 * printed (two sinc cycles inside the window; interpolating only at x_m = 4). */
RB_PROFILE(RB_T) rb_profile_wsinc(RB_T x, const rb_filter *f, RB_T *dh)
{
    RB_T dw, ds;
    RB_T w = rb_profile_cosbell(x, f, &dw); /* 0 (and dw 0) beyond x_m */
    real k = 4 * (real)RB_PI / f->p[0];
    RB_T s = rb_sinc_u(k * x, &ds);
    *dh = dw * s + w * ds * k;
    return w * s;
}

/* j(t) = 3 (sin t - t cos t) / t^3, the 3-sinc (inverse transform of a ball), j(0) = 1;
 * the series (truncated after t^8) near 0, where the difference cancels. t >= 0. */
RB_PROFILE(RB_T) rb_sinc3(RB_T t, RB_T *d)
{
    RB_T t2 = t * t, near = t < (real)RB_SERIES_LIMIT ? (RB_T)1 : (RB_T)0;
    RB_T v = near != 0 ? (RB_T)1 : t, c, s = RB_SINCOS(v, &c), v2 = v * v;
    RB_T j = 3 * (s - v * c) / (v2 * v);
    *d = near != 0 ? t * (-(real)1 / 5 + t2 * ((real)1 / 70 - t2 * ((real)1 / 2520 - t2 / 166320)))
                   : 3 * s / v2 - 3 * j / v;
    return near != 0 ? 1 - t2 / 10 * (1 - t2 / 28 * (1 - t2 / 54 * (1 - t2 / 88))) : j;
}

/* Windowed 3-sinc (§4.2, SPEC §3.1), p = {r_m, form}. form 0: (1 + cos(pi r/r_m)) j(4 pi r/r_m),
 * the spherical analogue of wsinc (band edge f_N at r_m = 4). form 1: the printed
 * (1 + cos(pi a)) (sin a - a cos a)/a^3, a = r/r_m, which is j(a)/3 up to the normalisation. */
RB_PROFILE(RB_T) rb_profile_w3sinc(RB_T r, const rb_filter *f, RB_T *dh)
{
    RB_T dw, dj;
    RB_T w = rb_profile_cosbell(r, f, &dw); /* 0 (and dw 0) beyond r_m */
    real k = (f->p[1] != 0 ? 1 : 4 * (real)RB_PI) / f->p[0];
    RB_T j = rb_sinc3(k * r, &dj);
    *dh = dw * j + w * dj * k;
    return w * j;
}

/* Pass-band optimal (§4.3, SPEC §3.2), p = {N, f_m, J}: the underlying continuous filter of
 * the designed discrete filters, h(delta - k) = w_k(delta), linear in delta between the table's
 * rows (row j: offset j/J, N taps k = -M..M; then J rows of their slopes in delta); support
 * [-M, M + 1), asymmetric. */
RB_PROFILE(RB_T) rb_profile_passband(RB_T x, const rb_filter *f, RB_T *dh)
{
    int n = (int)f->p[0], m = n / 2;
    real rows = f->p[2];
    RB_T cell = floor(x), pos = (x - cell) * rows, row = floor(pos), t = pos - row;
    RB_T k = -cell; /* the tap, valid in -M..M */
    /* first of the two table entries, kept inside the table where x is outside the support */
    RB_T at = fmin(fmax(fmin(row, rows - 1) * n + k + m, (real)0), (real)(rows * n - 1));
    RB_T a = rb_table_at(f->table, at), slope = rb_table_at(f->table, at + (rows + 1) * n);
    *dh = k >= -m && k <= m ? slope : 0;
    return k >= -m && k <= m ? a + t / rows * slope : 0;
}

/* A piecewise polynomial even in x (SPEC §15: the B-splines and their cardinal splines, o-MOMS,
 * the Panorama-Tools splines), from its table (src/catalogue/pieces.c): t[0] the offset o (0
 * where the knots are whole numbers, 1/2 where they are halves), t[1] the pieces P, t[2] the
 * terms D + 1 of each, then piece j's coefficients c_0 .. c_D of the polynomial in the
 * fraction u = s - j of s = |x| + o, j = floor(s) < P. Horner's rule, the derivative alongside. */
RB_PROFILE(RB_T) rb_profile_pieces(RB_T x, const rb_filter *f, RB_T *dh)
{
    RB_CONSTANT const real *t = f->table;
    int pieces = (int)t[1], terms = (int)t[2];
    RB_T s = fabs(x) + t[0], piece = fmin(floor(s), (real)(pieces - 1)), u = s - piece;
    RB_T v = 0, d = 0;
    for (int k = terms - 1; k >= 0; k--) {
        d = d * u + v;
        v = v * u + rb_piece_coefficient(t + 3, piece, pieces, terms, k);
    }
    *dh = s < (real)pieces ? RB_SIGN(x) * d : 0;
    /* the support half-open, [-r, r): at -r the last piece's end (the box's 1, the others' 0),
     * so that the box's taps at u = k + 1/2 sum to 1 (rb_axis_span) */
    return s < (real)pieces || (x < 0 && s == (real)pieces) ? v : 0;
}

/* The window w(u) of a windowed sinc on |u| < 1 (SPEC §15) and its derivative, from the words
 * src/catalogue/windows.c makes: t[0] the kind, then its numbers. */
#ifndef RB_WINDOW_KINDS
#define RB_WINDOW_KINDS
#define RB_WINDOW_COSINES 0 /* sum_j a_j cos(j omega u) as b0 + b1 c + b2 c^2 + b3 c^3 in
                               c = cos(omega u): t[1..4] = b0..b3, t[5] = omega */
#define RB_WINDOW_LANCZOS 1 /* sinc(u) */
#define RB_WINDOW_WELCH 2   /* 1 - u^2 */
#define RB_WINDOW_KAISER 3  /* I0(alpha sqrt(1 - u^2)) / I0(alpha): t[1] = alpha, t[2] = 1/I0(alpha) */
#define RB_KAISER_TERMS 32  /* of I0's series: enough to 1e-14 for alpha <= 20 */
#endif
RB_PROFILE(RB_T) rb_window(RB_T u, RB_CONSTANT const real *t, RB_T *dw)
{
    int kind = (int)t[0];
    if (kind == RB_WINDOW_COSINES) {
        RB_T c, s = RB_SINCOS(t[5] * u, &c);
        *dw = -t[5] * s * ((3 * t[4] * c + 2 * t[3]) * c + t[2]);
        return ((t[4] * c + t[3]) * c + t[2]) * c + t[1];
    }
    if (kind == RB_WINDOW_LANCZOS) {
        RB_T d, w = rb_sinc_u((real)RB_PI * u, &d);
        *dw = (real)RB_PI * d;
        return w;
    }
    if (kind == RB_WINDOW_WELCH) {
        *dw = -2 * u;
        return 1 - u * u;
    }
    /* Kaiser: I0(z) = sum_k q^k / k!^2 and I1(z) / z = sum_k q^k / (2 k! (k + 1)!), q = z^2 / 4 */
    real alpha = t[1];
    RB_T q = alpha * alpha / 4 * (1 - u * u), term = 1, i0 = 1, i1z = (real)0.5;
    for (int k = 1; k < RB_KAISER_TERMS; k++) {
        term *= q / (real)(k * k);
        i0 += term;
        i1z += term / (real)(2 * (k + 1));
    }
    *dw = -alpha * alpha * u * i1z * t[2];
    return i0 * t[2];
}

/* Windowed sinc (SPEC §15), p = {R, window, alpha, norm}: sinc(x) w(x / R) on |x| < R, the
 * ideal interpolator at unit spacing under the window stretched to the half-width R. */
RB_PROFILE(RB_T) rb_profile_sinc(RB_T x, const rb_filter *f, RB_T *dh)
{
    real R = f->p[0];
    RB_T ds, dw, s = rb_sinc_u((real)RB_PI * x, &ds), w = rb_window(x / R, f->table, &dw);
    *dh = fabs(x) < R ? (real)RB_PI * ds * w + s * dw / R : 0;
    return fabs(x) < R ? s * w : 0;
}
