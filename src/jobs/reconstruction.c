#include "jobs/reconstruction.h"

#include "common.h"
#include "catalogue/lattice.h"
#include "catalogue/prefilter.h"
#include "kernels/reconstruct.h" /* edge modes */

#include <float.h>
#include <stdio.h>
#include <math.h>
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
    int lattice = rb_family_lattice(f->family);
    if (v->lattice_kind != lattice) { /* a family reconstructs on its own lattice only */
        char spec[256], allowed[256];
        rb_filter_format(f, spec, sizeof spec);
        rb_lattice_families(v->lattice_kind, allowed, sizeof allowed);
        rb_error("filter '%s' reconstructs on the %s lattice, not on the volume's %s lattice "
                 "(allowed on %s: %s)", spec, rb_lattice(lattice)->name,
                 rb_lattice(v->lattice_kind)->name, rb_lattice(v->lattice_kind)->name, allowed);
        return RB_ERR_INPUT;
    }
    r->filter = *f;
    double poles[RB_MAX_POLES];
    int st = rb_filter_kernel(f, &r->kernel), npoles = rb_filter_poles(f, poles);
    if (st || !rb_filter_prefiltered(f)) return st;
    size_t count = rb_volume_count(v);
    if (!(r->owned = malloc(count * sizeof(float)))) {
        rb_error("out of memory for the prefiltered coefficients of %zu samples", count);
        return RB_ERR_RUNTIME;
    }
    memcpy(r->owned, v->samples, count * sizeof(float));
    r->lattice.samples = r->owned;
    if (lattice != RB_LATTICE_CC)
        st = rb_lattice_prefilter(&r->kernel, lattice, r->owned, v->n, edge == RB_EDGE_CLAMP);
    else if (rb_prefilter(r->owned, v->n, poles, npoles, edge == RB_EDGE_CLAMP))
        st = rb_no_memory("the prefiltered coefficients");
    if (st) rb_reconstruction_release(r);
    return st;
}

void rb_reconstruction_release(rb_reconstruction *r)
{
    free(r->owned);
    r->owned = NULL;
    r->lattice.samples = NULL;
}

const char *rb_stored_refusal(const rb_filter *f, int gradient)
{
    if (!f) return "the exact signal has no samples";
    if (rb_filter_prefiltered(f))
        return "a prefiltered filter's coefficients are floats, not the stored integers";
    if (gradient == RB_GRADIENT_LATTICE) return "the lattice gradient's volumes are floats";
    if (rb_filter_texture(f)) return "the texture filters read a float image";
    return NULL;
}

int rb_reconstruction_set_stored(rb_reconstruction *r, int bits)
{
    r->stored_bits = 0;
    if (!bits) return RB_OK;
    const char *why = rb_stored_refusal(r->exact ? NULL : &r->filter, r->gradient);
    char spec[256];
    rb_reconstruction_name(r, spec, sizeof spec);
    if (why) {
        rb_error("--device-type stored with '%s': %s", spec, why);
        return RB_ERR_INPUT;
    }
    const float *s = r->lattice.samples;
    size_t count = rb_volume_count(&r->lattice);
    float lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < count; i++) lo = fminf(lo, s[i]), hi = fmaxf(hi, s[i]);
    double step = hi > lo ? ((double)hi - lo) / (ldexp(1, bits) - 1) : 1;
    /* the float decoding of lo + step q moved each sample by at most an ulp of the largest */
    double slack = 0.05 + FLT_EPSILON * fmax(fabs(lo), fabs(hi)) / step;
    if (slack >= 0.4) {
        rb_error("--device-type stored: floats cannot hold the u%d steps of [%.9g, %.9g] "
                 "(the range is too narrow for its offset)", bits, lo, hi);
        return RB_ERR_INPUT;
    }
    for (size_t i = 0; i < count; i++) {
        double q = (s[i] - (double)lo) / step;
        if (fabs(q - round(q)) > slack) {
            rb_error("--device-type stored: sample %zu (%.9g) is not on the u%d grid of [%.9g, "
                     "%.9g]: give --storage u%d", i, s[i], bits, lo, hi, bits);
            return RB_ERR_INPUT;
        }
    }
    r->stored_bits = bits;
    r->stored_lo = lo;
    r->stored_step = step;
    return RB_OK;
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
    if (gradient == RB_GRADIENT_LATTICE && !r->exact &&
        rb_family_symmetry(r->kernel.family) == RB_BOX) {
        char spec[256];
        rb_filter_format(&r->filter, spec, sizeof spec);
        rb_error("--gradient lattice: '%s' is a lattice filter, whose samples have no CC grid "
                 "of central differences (allowed: exact, central)", spec);
        return RB_ERR_INPUT;
    }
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

void rb_reconstruction_build_options(const rb_reconstruction *r, const rb_cl *cl, int fp64,
                                     char *buf, size_t size)
{
    rb_filter_build_options(&r->kernel, fp64, buf, size);
    rb_cl_words_option(cl, &r->kernel, fp64, buf, size);
    size_t used = strlen(buf);
    used += (size_t)snprintf(buf + used, size - used, " -DRB_GRADIENT=%d", r->gradient);
    if (used < size && r->stored_bits) /* lo and step as the floats the kernels use */
        used += (size_t)snprintf(buf + used, size - used,
                                 " -DRB_STORED=%s -DRB_STORED_LO=%af -DRB_STORED_STEP=%af",
                                 r->stored_bits == 8 ? "uchar" : "ushort", (float)r->stored_lo,
                                 (float)r->stored_step);
    if (used < size && rb_filter_texture(&r->kernel)) /* its sampler's addressing: the edge */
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

/* The stored integers q = (sample - lo) / step, and the words. */
static int stored_upload(rb_cl *cl, const rb_reconstruction *r, int fp64, cl_mem *samples,
                         cl_mem *words)
{
    size_t count = rb_volume_count(&r->lattice), width = (size_t)r->stored_bits / 8;
    unsigned char *q = malloc(count * width);
    if (!q) return rb_no_memory("the stored samples");
    for (size_t i = 0; i < count; i++) {
        long k = lround((r->lattice.samples[i] - r->stored_lo) / r->stored_step);
        if (width == 1) q[i] = (unsigned char)k;
        else ((unsigned short *)(void *)q)[i] = (unsigned short)k;
    }
    int st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, count * width, q, samples);
    free(q);
    return st ? st : rb_cl_filter_buffer(cl, &r->kernel, fp64, words);
}

int rb_reconstruction_upload(rb_cl *cl, const rb_reconstruction *r, int fp64, cl_mem *samples,
                             cl_mem *words)
{
    const rb_volume *v = &r->lattice;
    *words = NULL;
    size_t volumes = r->gradient == RB_GRADIENT_LATTICE && !r->exact ? 4 : 1;
    char spec[256];
    rb_reconstruction_name(r, spec, sizeof spec);
    if (r->stored_bits) return stored_upload(cl, r, fp64, samples, words);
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
