/* Normalised filter profile and derivative at given abscissae: lets tests compare the
 * device's evaluation of the catalogue with the host's. Built with the family's options
 * (rb_family_build_options). */
#include "filters.h"

__kernel void filter_eval(RB_CONSTANT const real *filter_words, __global const float *x,
                          __global float *out, const int count)
{
    int i = get_global_id(0);
    if (i >= count) return;
    rb_filter f = rb_filter_from_words(filter_words);
    real dw;
    out[2 * i] = rb_filter_weight(&f, x[i], &dw);
    out[2 * i + 1] = dw;
}

/* The layout the device gives the struct arguments of kernels/args.h (sizes and the offsets of
 * the members after the vectors), for the test that the host's is the same. */
#include "args.h"

__kernel void args_layout(__global int *out)
{
    rb_lattice_arg l;
    rb_camera_arg c;
    rb_march_arg m;
    const int values[] = {
        sizeof l, (int)((char *)&l.edge - (char *)&l),
        sizeof c, (int)((char *)&c.pixel - (char *)&c), (int)((char *)&c.height - (char *)&c),
        sizeof m, (int)((char *)&m.bricks - (char *)&m), (int)((char *)&m.brick_size - (char *)&m)};
    for (int i = 0; i < 8; i++) out[i] = values[i];
}
