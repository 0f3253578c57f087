/* Box splines in three dimensions (issue 28, SPEC §17), evaluated by de Boor's recurrence
 * (de Boor, Höllig & Riemenschneider, "Box Splines", 1993, ch. I): exact for any direction
 * matrix, at a cost exponential in its columns, so this is the host's reference that the fast
 * forms of the kernels are checked against, not a form to ship. */
#ifndef RB_BOXSPLINE_H
#define RB_BOXSPLINE_H

#include <stddef.h>

#define RB_BOX_MAX_DIRECTIONS 24 /* bcc-cubic's autocorrelation: its 12 columns twice */

typedef struct {
    int n;                                 /* columns, 3 to RB_BOX_MAX_DIRECTIONS */
    double xi[RB_BOX_MAX_DIRECTIONS][3];   /* the directions, world units */
} rb_box;

/* M_Xi(x) of the box spline centred on the origin: the uncentred M_Xi (the density of
 * sum_j t_j xi_j with t uniform on [0, 1)^n: integral 1, support Xi [0, 1]^n) at x + sum xi / 2.
 * Its gradient into grad unless NULL, from D_xi M_Xi = M_{Xi \ xi} - M_{Xi \ xi}(. - xi) along
 * three independent directions (on a knot plane of a C0 spline, where no gradient exists, the
 * half-open parallelepipeds take one side's). */
double rb_box_value(const rb_box *b, const double x[3], double grad[3]);

/* The box spline of a lattice's directions (rb_lattice_direction, units of h), each `copies`
 * times. */
rb_box rb_lattice_box(int kind, int copies);

/* Whether the columns span R^3 (else M_Xi is not a function). */
int rb_box_spans(const rb_box *b);

/* A box spline symmetric under the cube's 48 symmetries (signs and permutations of the axes)
 * as the polynomial pieces the kernels evaluate (rb_box_pieces in kernels/boxsplines.h): b's
 * directions in units of the lattice's h, its values times scale (the lattice's 1 / cosets, so
 * that the weights sum to 1), planes families of knot planes n . x in Z by their normals n.
 * Into *table (malloc'd, the RB_BOX_W_* layout) the pieces of the cells those planes cut from
 * 0 <= x <= y <= z, each fitted to the recurrence and checked at other points of its cell; its
 * length. 0 with a message where a cell is no polynomial (a family of planes missing). */
size_t rb_box_make_pieces(const rb_box *b, double scale, int planes, const double (*normal)[3],
                          double **table);

#endif
