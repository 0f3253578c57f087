/* Normalised filter profile and derivative at given abscissae: lets tests compare the
 * device's evaluation of the catalogue with the host's. Built with the family's options
 * (rb_family_build_options). */
#include "filters.h"

__kernel void filter_eval(__constant real *filter_words, __global const float *x,
                          __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    real dw;
    out[2 * i] = rb_filter_weight(&f, x[i], &dw);
    out[2 * i + 1] = dw;
}
