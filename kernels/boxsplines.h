/* The lattice filters' closed forms (issue 28), for the host's reference and the kernels alike,
 * each checked in tests/test_boxsplines.c against de Boor's recurrence (catalogue/boxspline.h).
 * Arguments in units of the lattice's cubic spacing h; values normalised to sum to 1 over the
 * lattice (the box spline over the lattice's density). */
#ifndef RB_BOXSPLINES_H
#define RB_BOXSPLINES_H

#include "rb_shim.h"

/* On a knot plane a C0 filter has two gradients. Every lattice filter takes the one of the piece
 * that holds x + (e, e^2, e^3) for a vanishing e > 0: the piece beyond the plane towards +x,
 * else +y, else +z, as the taps' half-open span [-r, r) and CC's fractions in [0, 1) do. Summed
 * over the taps, each weighed on that side, the gradient is then one side's, never a mixture of
 * the two sides' (the derivative of neither). */

/* The sign of t + e: the slope of |t| on the + side (1 at t = 0, of either sign). */
RB_INLINE real rb_side_sign(real t) { return t >= 0 ? 1 : -1; }

/* Whether |t_i + e_i| < |t_j + e_j| on the + side, i < j: on a tie, the earlier axis moves the
 * more, towards 0 where t_i < 0. */
RB_INLINE int rb_side_less(real ti, real tj) { return fabs(ti) < fabs(tj) || (fabs(ti) == fabs(tj) && ti < 0); }

/* BCC's linear box spline, the four directions (h/2)(±1, ±1, 1) (Entezari, Van De Ville &
 * Möller, TVCG 2008): linear on each of the 12 pyramids from its centre to a face of the
 * rhombic dodecahedron |x_i| + |x_j| <= 1, so 1 - (the two largest |x_i|) inside; 1 at the
 * centre, 0 at every other BCC point (interpolating), C0. The gradient -sign(x_i) on those two
 * axes, the + side's where pyramids meet. */
RB_INLINE real rb_box_bcc_linear(real x, real y, real z, RB_CONSTANT const real *table,
                                 real *grad)
{
    (void)table;
    /* the axis of the smallest |x_i| drops out; p < q are the two that stay */
    int drop = rb_side_less(x, y) && rb_side_less(x, z) ? 0 : (rb_side_less(y, z) ? 1 : 2);
    real xp = drop == 0 ? y : x, xq = drop == 2 ? y : z;
    real v = 1 - (fabs(xp) + fabs(xq));
    /* on the boundary (v = 0) the + side is inside where x_p + e_p moves towards 0 */
    int inside = v > 0 || (v == 0 && xp < 0);
    if (grad) {
        grad[0] = inside && drop != 0 ? -rb_side_sign(x) : 0;
        grad[1] = inside && drop != 1 ? -rb_side_sign(y) : 0;
        grad[2] = inside && drop != 2 ? -rb_side_sign(z) : 0;
    }
    return inside ? v : 0;
}

/* Trilinear interpolation on BCC and FCC (Domonkos & Csébfalvi, VMV 2010; catalogue.c's
 * bcc_trilinear, fcc_trilinear): on the lattice of spacing 1/2 of which BCC is a quarter and
 * FCC a half, each missing point the mean of its BCC neighbours 1/2 away (two, along one axis)
 * or its FCC ones (six), T(u) the tensor tent at u = 2x: the weight T(u) + share
 * sum_(a, +-) T(u -+ e_a), share 1/2 or 1/6; 1 at the centre, 0 at every other lattice point,
 * C0. The gradient of each tent product, the + side's on the planes where it kinks. */
RB_INLINE real rb_tent_product(real u, real v, real w, real *g)
{
    /* the + side's piece: each tent on [-1, 1), its slope at a kink the one beyond it */
    if (!(u >= -1 && u < 1 && v >= -1 && v < 1 && w >= -1 && w < 1)) {
        g[0] = g[1] = g[2] = 0;
        return 0;
    }
    real a = 1 - fabs(u), b = 1 - fabs(v), c = 1 - fabs(w);
    g[0] = -rb_side_sign(u) * b * c, g[1] = -rb_side_sign(v) * a * c, g[2] = -rb_side_sign(w) * a * b;
    return a * b * c;
}

RB_INLINE real rb_trilinear_dc(real x, real y, real z, real share, real *grad)
{
    real u[3] = {2 * x, 2 * y, 2 * z}, g[3], sum[3], v = rb_tent_product(u[0], u[1], u[2], sum);
    for (int a = 0; a < 3; a++)
        for (int s = -1; s <= 1; s += 2) {
            real w[3] = {u[0], u[1], u[2]};
            w[a] -= s;
            v += share * rb_tent_product(w[0], w[1], w[2], g);
            for (int b = 0; b < 3; b++) sum[b] += share * g[b];
        }
    if (grad)
        for (int b = 0; b < 3; b++) grad[b] = 2 * sum[b]; /* d/dx = 2 d/du */
    return v;
}

RB_INLINE real rb_box_bcc_trilinear(real x, real y, real z, RB_CONSTANT const real *table,
                                    real *grad)
{
    return (void)table, rb_trilinear_dc(x, y, z, (real)0.5, grad);
}

RB_INLINE real rb_box_fcc_trilinear(real x, real y, real z, RB_CONSTANT const real *table,
                                    real *grad)
{
    return (void)table, rb_trilinear_dc(x, y, z, (real)1 / 6, grad);
}

/* The tensor-product cubic B-spline on BCC, quasi-interpolating (after Csébfalvi, TVCG 2010;
 * catalogue.c's bcc_cubic): B(x) B(y) B(z), B the centred cubic B-spline of knots h apart,
 * convolved with the discrete filter (7/3) delta - (1/6) sum over the 8 nearest BCC points
 * (+-1/2, +-1/2, +-1/2), which cancels B's |w|^2 term (1 - (2/3) pi^2 |w|^2) so that the
 * reconstruction has approximation order 4; over the density 2. The 8 neighbours' sum
 * factorises: prod_a (B(x_a - 1/2) + B(x_a + 1/2)). C2, not interpolating. */
RB_INLINE real rb_cubic_bspline(real t, real *d)
{
    real a = fabs(t), s = copysign((real)1, t), u = 2 - a;
    int inner = a < 1, outer = a < 2;
    *d = inner ? s * a * (real)(1.5 * a - 2) : outer ? -s * u * u / 2 : 0;
    return inner ? (real)2 / 3 - a * a + a * a * a / 2 : outer ? u * u * u / 6 : 0;
}

RB_INLINE real rb_box_bcc_cubic(real x, real y, real z, RB_CONSTANT const real *table, real *grad)
{
    (void)table;
    real c[3] = {x, y, z}, b[3], db[3], n[3], dn[3];
    for (int a = 0; a < 3; a++) {
        real d1, d2;
        b[a] = rb_cubic_bspline(c[a], &db[a]);
        n[a] = rb_cubic_bspline(c[a] - (real)0.5, &d1) + rb_cubic_bspline(c[a] + (real)0.5, &d2);
        dn[a] = d1 + d2;
    }
    const real centre = (real)7 / 6, side = -(real)1 / 12; /* the taps over the density 2 */
    if (grad) {
        grad[0] = centre * db[0] * b[1] * b[2] + side * dn[0] * n[1] * n[2];
        grad[1] = centre * b[0] * db[1] * b[2] + side * n[0] * dn[1] * n[2];
        grad[2] = centre * b[0] * b[1] * db[2] + side * n[0] * n[1] * dn[2];
    }
    return centre * b[0] * b[1] * b[2] + side * n[0] * n[1] * n[2];
}

/* A box spline as polynomial pieces (rb_box_make_pieces in catalogue/boxspline.h, made on the
 * host from de Boor's recurrence): one polynomial of the spline's degree on each cell that its
 * families of knot planes n . a in Z cut from the fundamental domain 0 <= a0 <= a1 <= a2 of the
 * cube's symmetries, a = the sorted |x_i|. The words: degree, planes, pieces; per plane family
 * its normal, the lowest floor(n . a) of a cell where the spline is not 0, and their range;
 * for each cell of that box of floors its piece, or -1 (0 there); per piece its centre and
 * coefficients of (a - centre)^(i, j, k), i from degree down, then j, then k.
 *
 * A family whose n . a is never positive on the domain has a mirror of it among its planes
 * (a0 = a1, a1 = a2): there its floor would leave the cells' box, so such a family takes
 * ceil(n . a) - 1, the floor but on its planes, where the cells on both sides agree. */
#define RB_BOX_W_DEGREE 0
#define RB_BOX_W_PLANES 1
#define RB_BOX_W_PIECES 2
#define RB_BOX_W_HEADER 3
#define RB_BOX_PLANE_WORDS 6 /* normal, whether never positive, lowest floor, range */
#define RB_BOX_MAX_PLANES 8
#define RB_BOX_MAX_DEGREE 5
/* The coefficients of a polynomial of degree d in three variables. */
#define RB_BOX_TERMS(d) (((d) + 1) * ((d) + 2) * ((d) + 3) / 6)
#define RB_BOX_MAX_TERMS RB_BOX_TERMS(RB_BOX_MAX_DEGREE)

/* The piece's polynomial at w by Horner's rule along each axis, with its partials into g. */
RB_INLINE real rb_box_polynomial(RB_CONSTANT const real *c, int degree, const real *w, real *g)
{
    real v = 0, vx = 0, vy = 0, vz = 0;
    int at = 0;
    for (int i = degree; i >= 0; i--) {
        real p = 0, py = 0, pz = 0; /* the coefficient of w0^i: a polynomial in w1, w2 */
        for (int j = degree - i; j >= 0; j--) {
            real q = 0, qz = 0;
            for (int k = degree - i - j; k >= 0; k--) qz = qz * w[2] + q, q = q * w[2] + c[at++];
            py = py * w[1] + p, pz = pz * w[1] + qz, p = p * w[1] + q;
        }
        vx = vx * w[0] + v, vy = vy * w[0] + py, vz = vz * w[0] + pz, v = v * w[0] + p;
    }
    g[0] = vx, g[1] = vy, g[2] = vz;
    return v;
}

/* The cell index of a along a plane family: floor(n . a), or ceil(n . a) - 1 for a family never
 * positive on the domain. */
RB_INLINE int rb_box_floor(RB_CONSTANT const real *plane, const real *a)
{
    real t = plane[0] * a[0] + plane[1] * a[1] + plane[2] * a[2];
    return plane[3] != 0 ? -(int)floor(-t) - 1 : (int)floor(t);
}

RB_INLINE real rb_box_pieces(real x, real y, real z, RB_CONSTANT const real *table, real *grad)
{
    real a[3] = {fabs(x), fabs(y), fabs(z)}, sign[3] = {x < 0 ? -1 : 1, y < 0 ? -1 : 1, z < 0 ? -1 : 1};
    int axis[3] = {0, 1, 2}; /* a[r] is |x_axis[r]| */
    for (int pass = 0; pass < 2; pass++)
        for (int r = 0; r < 2 - pass; r++)
            if (a[r] > a[r + 1]) {
                real t = a[r];
                int s = axis[r];
                a[r] = a[r + 1], axis[r] = axis[r + 1], a[r + 1] = t, axis[r + 1] = s;
            }
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    int planes = (int)table[RB_BOX_W_PLANES], cell = 0, stride = 1;
    RB_CONSTANT const real *plane = table + RB_BOX_W_HEADER;
    for (int p = 0; p < planes; p++, plane += RB_BOX_PLANE_WORDS) {
        int k = rb_box_floor(plane, a) - (int)plane[4];
        if (k < 0 || k >= (int)plane[5]) return 0;
        cell += k * stride;
        stride *= (int)plane[5];
    }
    int piece = (int)plane[cell], degree = (int)table[RB_BOX_W_DEGREE];
    if (piece < 0) return 0;
    int words = 3 + RB_BOX_TERMS(degree);
    RB_CONSTANT const real *c = plane + stride + piece * words;
    real w[3] = {a[0] - c[0], a[1] - c[1], a[2] - c[2]}, g[3];
    real v = rb_box_polynomial(c + 3, degree, w, g);
    if (grad)
        for (int r = 0; r < 3; r++) grad[axis[r]] = sign[axis[r]] * g[r];
    return v;
}

#endif
