/* Box splines in three dimensions (issue 28, SPEC §17), evaluated by de Boor's recurrence
 * (de Boor, Höllig & Riemenschneider, "Box Splines", 1993, ch. I): exact for any direction
 * matrix, at a cost exponential in its columns, so this is the host's reference that the fast
 * forms of the kernels are checked against, not a form to ship. */
#ifndef RB_BOXSPLINE_H
#define RB_BOXSPLINE_H

#define RB_BOX_MAX_DIRECTIONS 8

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

/* Whether the columns span R^3 (else M_Xi is not a function). */
int rb_box_spans(const rb_box *b);

#endif
