#include "jobs/reconstruction.h"

#include "common.h"
#include "catalogue/prefilter.h"
#include "kernels/reconstruct.h" /* edge modes */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int rb_reconstruction_make(rb_reconstruction *r, const rb_volume *v, const rb_filter *f,
                           int edge)
{
    memset(r, 0, sizeof *r);
    r->exact = f == NULL;
    r->volume = v;
    r->lattice = *v;
    r->edge = edge;
    if (!f) return RB_OK;
    r->filter = *f;
    double poles[RB_MAX_POLES];
    int st = rb_filter_kernel(f, &r->kernel), npoles = rb_filter_poles(f, poles);
    if (st || npoles == 0) return st;
    size_t count = rb_volume_count(v);
    if ((r->owned = malloc(count * sizeof(float))))
        memcpy(r->owned, v->samples, count * sizeof(float));
    if (!r->owned ||
        rb_prefilter(r->owned, v->n, poles, npoles, edge == RB_EDGE_CLAMP)) {
        rb_reconstruction_release(r);
        rb_error("out of memory for the prefiltered coefficients of %zu samples", count);
        return RB_ERR_RUNTIME;
    }
    r->lattice.samples = r->owned;
    return RB_OK;
}

void rb_reconstruction_release(rb_reconstruction *r)
{
    free(r->owned);
    r->owned = NULL;
    r->lattice.samples = NULL;
}

rb_lattice_arg rb_reconstruction_lattice(const rb_reconstruction *r)
{
    const rb_volume *v = &r->lattice;
    rb_lattice_arg l = {.n = {{v->n[0], v->n[1], v->n[2], 0}}, .edge = r->edge};
    for (int a = 0; a < 3; a++) {
        l.origin.s[a] = (float)v->origin[a];
        l.inv_spacing.s[a] = (float)(1 / v->spacing[a]);
    }
    return l;
}

int rb_reconstruction_upload(rb_cl *cl, const rb_reconstruction *r, int fp64, cl_mem *samples,
                             cl_mem *words)
{
    const rb_volume *v = &r->lattice;
    *words = NULL;
    int st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, rb_volume_count(v) * sizeof(float), v->samples,
                          samples);
    if (st) return st;
    if (r->exact) return rb_cl_real_buffer(cl, fp64, (double[RB_FILTER_WORDS]){0}, RB_FILTER_WORDS,
                                           words);
    return rb_cl_filter_buffer(cl, &r->kernel, fp64, words);
}

void rb_reconstruction_name(const rb_reconstruction *r, char *buf, size_t size)
{
    if (r->exact) snprintf(buf, size, "exact");
    else rb_filter_format(&r->filter, buf, size);
}
