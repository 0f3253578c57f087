#include "jobs/peak.h"

#include "kernels/peak.h"

#include <stdlib.h>
#include <string.h>

/* Work-items of each microkernel: 2^16 x 8192 FMAs, 2^16 x 256 loads, 2^26 floats read. */
#define PEAK_ITEMS (1u << 16)
#define STREAM_FLOATS (1u << 26)

/* A buffer of n floats, filled with a ramp so that the loads read numbers. */
static int float_buffer(rb_cl *cl, size_t n, cl_mem *mem)
{
    float *v = malloc(n * sizeof *v);
    if (!v) return rb_no_memory("a peak microkernel's array");
    for (size_t i = 0; i < n; i++) v[i] = (float)(i & 1023) / 1024;
    int st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, n * sizeof *v, v, mem);
    free(v);
    return st;
}

static int set_up(rb_cl *cl, int which, size_t gather_floats, rb_cl_job *j, size_t *items,
                  double *operations)
{
    cl_mem *data = &j->buffers[0], *out = &j->buffers[1];
    cl_kernel *k = &j->kernels[0];
    int st;
    if (which == RB_PEAK_FLOPS) {
        float a = 0.999f, b = 0.5f;
        *items = PEAK_ITEMS;
        *operations = (double)PEAK_ITEMS * RB_PEAK_FMAS;
        if ((st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, *items * sizeof(float), NULL, out)) ||
            (st = rb_cl_kernel(j->program, "peak_flops", k)))
            return st;
        return rb_cl_args(*k, RB_ARG(*out), RB_ARG(a), RB_ARG(b));
    }
    if (which == RB_PEAK_GATHER || which == RB_PEAK_LOAD_CACHED) {
        cl_uint bits = 1;
        if (which == RB_PEAK_LOAD_CACHED) gather_floats = RB_PEAK_CACHED_FLOATS;
        while (((size_t)1 << bits) < gather_floats) bits++;
        *items = PEAK_ITEMS;
        *operations = (double)PEAK_ITEMS * RB_PEAK_LOADS;
        const char *name = which == RB_PEAK_GATHER ? "peak_gather" : "peak_load_cached";
        if ((st = float_buffer(cl, (size_t)1 << bits, data)) ||
            (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, *items * sizeof(float), NULL, out)) ||
            (st = rb_cl_kernel(j->program, name, k)))
            return st;
        return rb_cl_args(*k, RB_ARG(*data), RB_ARG(bits), RB_ARG(*out));
    }
    size_t floats = STREAM_FLOATS;
    /* halved to fit the device, but at least 1024 work-items: a whole number of groups */
    while (floats * sizeof(float) > cl->max_alloc / 2 && floats > 1024 * RB_PEAK_STREAM) floats /= 2;
    *items = floats / RB_PEAK_STREAM;
    *operations = (double)(floats + *items) * sizeof(float);
    if ((st = float_buffer(cl, floats, data)) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, *items * sizeof(float), NULL, out)) ||
        (st = rb_cl_kernel(j->program, "peak_bandwidth", k)))
        return st;
    return rb_cl_args(*k, RB_ARG(*data), RB_ARG(*out));
}

int rb_peak_prepare(rb_cl *cl, int which, size_t gather_floats, rb_cl_job *j, double *operations)
{
    size_t items = 0, local = 64;
    memset(j, 0, sizeof *j);
    int st = rb_cl_build(cl, "peak.cl", "-cl-single-precision-constant", &j->program);
    if (!st) st = set_up(cl, which, gather_floats, j, &items, operations);
    if (!st) st = rb_cl_launch_sized(cl, j->kernels[0], 1, &items, &local, &j->launches[0]);
    if (st) {
        rb_cl_job_release(j);
        return st;
    }
    j->nlaunches = 1;
    j->result = j->buffers[1];
    return RB_OK;
}
