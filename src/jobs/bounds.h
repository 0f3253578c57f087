/* Conservative bounds of a reconstruction over bricks of the lattice, for empty-space
 * skipping in the renderer: a ray marching below the isovalue jumps over every brick whose
 * upper bound is below it, since no crossing can lie there. */
#ifndef RB_BOUNDS_H
#define RB_BOUNDS_H

#include "catalogue/catalogue.h"
#include "catalogue/volume.h"

/* Over all positions x, with k over the integer lattice and h the normalised 3D filter:
 * sum_k |h(x - k)| <= abs_max, sum_k h(x - k) in [sum_lo, sum_hi], and along any unit
 * direction e, sum_k |e . grad h(x - k)| <= grad_abs_max and |e . grad sum_k h(x - k)| <=
 * grad_sum_max. */
typedef struct {
    double abs_max, sum_lo, sum_hi, grad_abs_max, grad_sum_max;
} rb_tap_sums;

void rb_filter_tap_sums(const rb_filter *f, rb_tap_sums *out);

/* Lattice positions u (sample i at u = i) are in brick floor((u + 1/2) / size) per axis, the
 * bricks tiling the lattice box [-1/2, n - 1/2]. On brick b (b = (bz * count[1] + by) *
 * count[0] + bx) the reconstruction f satisfies bound[4 b] <= f <= bound[4 b + 1] and
 * |e . grad f| <= bound[4 b + 2] (lattice units) along any unit direction e. */
typedef struct {
    int size, count[3];
    float *bound;
} rb_bricks;

#define RB_BRICK_SIZE 4

int rb_bricks_build(const rb_volume *v, const rb_filter *f, int edge, int size, rb_bricks *b);
void rb_bricks_free(rb_bricks *b);

#endif
