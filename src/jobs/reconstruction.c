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

const char *const rb_gradient_names[] = {"exact", "central", "lattice", NULL};

/* Sample i + step (stride apart along an axis of n) as the edge mode reads it. */
static float edge_sample(const float *s, long i, int k, int step, int n, long stride, int edge)
{
    int at = k + step;
    if (at >= 0 && at < n) return s[i + step * stride];
    return edge == RB_EDGE_ZERO ? 0 : s[i];
}

int rb_reconstruction_set_gradient(rb_reconstruction *r, int gradient)
{
    if (gradient != RB_GRADIENT_EXACT && !r->exact && rb_filter_texture(&r->kernel)) {
        char spec[256];
        rb_filter_format(&r->filter, spec, sizeof spec);
        rb_error("--gradient %s: '%s' reads its samples through the texture unit, whose "
                 "gradient is exact only (the fetches of the derivative's weights)",
                 rb_gradient_names[gradient], spec);
        return RB_ERR_INPUT;
    }
    r->gradient = gradient;
    if (gradient != RB_GRADIENT_LATTICE || r->exact) return RB_OK;
    const rb_volume *v = r->volume;
    size_t count = rb_volume_count(v);
    float *all = malloc(4 * count * sizeof *all);
    if (!all) return rb_no_memory("the gradient volumes");
    memcpy(all, r->lattice.samples, count * sizeof *all);
    const long stride[3] = {1, v->n[0], (long)v->n[0] * v->n[1]};
    for (size_t i = 0; i < count; i++) {
        int k[3] = {(int)(i % v->n[0]), (int)(i / v->n[0] % v->n[1]), (int)(i / stride[2])};
        for (int a = 0; a < 3; a++)
            all[(a + 1) * count + i] =
                0.5f * (edge_sample(v->samples, (long)i, k[a], 1, v->n[a], stride[a], r->edge) -
                        edge_sample(v->samples, (long)i, k[a], -1, v->n[a], stride[a], r->edge));
    }
    double poles[RB_MAX_POLES];
    int npoles = rb_filter_poles(&r->filter, poles);
    for (int a = 1; a <= 3 && npoles; a++)
        if (rb_prefilter(all + a * count, v->n, poles, npoles, r->edge == RB_EDGE_CLAMP)) {
            free(all);
            return rb_no_memory("the gradient volumes' coefficients");
        }
    free(r->owned);
    r->owned = all;
    r->lattice.samples = all;
    return RB_OK;
}

void rb_reconstruction_build_options(const rb_reconstruction *r, int fp64, char *buf,
                                     size_t size)
{
    rb_filter_build_options(&r->kernel, fp64, buf, size);
    size_t used = strlen(buf);
    used += (size_t)snprintf(buf + used, size - used, " -DRB_GRADIENT=%d", r->gradient);
    if (rb_filter_texture(&r->kernel)) /* its sampler's addressing: the edge mode */
        snprintf(buf + used, size - used, " -DRB_TEXTURE=%d", r->edge + 1);
}

rb_lattice_arg rb_reconstruction_lattice(const rb_reconstruction *r)
{
    const rb_volume *v = &r->lattice;
    rb_lattice_arg l = {.n = {{v->n[0], v->n[1], v->n[2], 0}}, .edge = r->edge,
                        .gradient = r->gradient};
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
    size_t volumes = r->gradient == RB_GRADIENT_LATTICE && !r->exact ? 4 : 1;
    char spec[256];
    rb_reconstruction_name(r, spec, sizeof spec);
    int st = !r->exact && rb_filter_texture(&r->kernel)
                 ? rb_cl_image3d(cl, v->n, v->samples, spec, samples)
                 : rb_cl_buffer(cl, CL_MEM_READ_ONLY, volumes * rb_volume_count(v) * sizeof(float),
                          v->samples, samples);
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
