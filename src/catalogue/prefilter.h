/* Prefilters (SPEC §12): samples made into the coefficients of a kernel filter that, convolved
 * with them, interpolates every sample. A family's entry names the poles (rb_coefficients_info);
 * this module turns them into the exact inverse of the sampled kernel on the zero-padded
 * lattice. */
#ifndef RB_PREFILTER_H
#define RB_PREFILTER_H

/* The coefficients c with (b * c)[i] = s[i] at every sample along each axis in turn, in place,
 * where c outside the lattice is 0 (the kernels' zero edge) or, with clamp, the nearest edge
 * coefficient (the clamp edge, as the kernels read it); b the sampled kernel whose poles these are:
 * b(x) = prod_k (x^-1 + t_k + x) / g, t_k = -(z_k + 1/z_k), g = prod_k (1 - z_k)^2 / (-z_k)
 * (b sums to 1). Per line, the banded system prod_k (...) c = g s is solved in double by a
 * causal pass (forward elimination) and an anticausal one (back substitution), whose
 * multipliers converge to the poles within a few samples of the edge; no pivoting, as the
 * sampled B-splines' matrices are positive definite. RB_ERR_RUNTIME when out of memory. */
int rb_prefilter(float *samples, const int n[3], const double *poles, int npoles, int clamp);

#endif
