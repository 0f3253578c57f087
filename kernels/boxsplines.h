/* The lattice filters' closed forms (issue 28), for the host's reference and the kernels alike,
 * each checked in tests/test_boxsplines.c against de Boor's recurrence (catalogue/boxspline.h).
 * Arguments in units of the lattice's cubic spacing h; values normalised to sum to 1 over the
 * lattice (the box spline over the lattice's density). */
#ifndef RB_BOXSPLINES_H
#define RB_BOXSPLINES_H

#include "rb_shim.h"

/* BCC's linear box spline, the four directions (h/2)(±1, ±1, 1) (Entezari, Van De Ville &
 * Möller, TVCG 2008): linear on each of the 12 pyramids from its centre to a face of the
 * rhombic dodecahedron |x_i| + |x_j| <= 1, so 1 - (the two largest |x_i|) inside; 1 at the
 * centre, 0 at every other BCC point (interpolating), C0. The gradient -sign(x_i) on those two
 * axes (one side's on the planes where two pyramids meet). */
RB_INLINE real rb_box_bcc_linear(real x, real y, real z, real *grad)
{
    real ax = fabs(x), ay = fabs(y), az = fabs(z);
    /* the axis of the smallest |x_i| drops out */
    int drop = ax <= ay && ax <= az ? 0 : (ay <= az ? 1 : 2);
    real v = 1 - (ax + ay + az - (drop == 0 ? ax : drop == 1 ? ay : az));
    int inside = v > 0;
    if (grad) {
        grad[0] = inside && drop != 0 ? -copysign((real)1, x) : 0;
        grad[1] = inside && drop != 1 ? -copysign((real)1, y) : 0;
        grad[2] = inside && drop != 2 ? -copysign((real)1, z) : 0;
    }
    return inside ? v : 0;
}

#endif
