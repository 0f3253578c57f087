#include "prefilter.h"

#include "common.h"

#include <stdlib.h>
#include <string.h>

/* One line of count values, stride apart: solve the tridiagonal system in double. */
static void prefilter_line(float *s, long stride, int count, double *m, double *d)
{
    m[0] = 4;
    d[0] = 6.0 * s[0];
    for (int i = 1; i < count; i++) { /* causal */
        double w = 1 / m[i - 1];
        m[i] = 4 - w;
        d[i] = 6.0 * s[i * stride] - w * d[i - 1];
    }
    double c = d[count - 1] / m[count - 1];
    s[(long)(count - 1) * stride] = (float)c;
    for (int i = count - 2; i >= 0; i--) { /* anticausal */
        c = (d[i] - c) / m[i];
        s[i * stride] = (float)c;
    }
}

int rb_prefilter_bspline(float *samples, const int n[3])
{
    int most = n[0] > n[1] ? (n[0] > n[2] ? n[0] : n[2]) : (n[1] > n[2] ? n[1] : n[2]);
    double *m = malloc(2 * (size_t)most * sizeof *m);
    if (!m) return RB_ERR_RUNTIME;
    const long stride[3] = {1, n[0], (long)n[0] * n[1]};
    for (int a = 0; a < 3; a++) {
        int u = (a + 1) % 3, v = (a + 2) % 3; /* the other two axes */
        for (int j = 0; j < n[v]; j++)
            for (int i = 0; i < n[u]; i++)
                prefilter_line(samples + i * stride[u] + j * stride[v], stride[a], n[a], m, m + most);
    }
    free(m);
    return RB_OK;
}

int rb_reconstruction_make(const rb_filter *f, const rb_volume *v, rb_reconstruction *r)
{
    const rb_family_info *info = rb_family(f->family);
    r->filter = *f;
    r->volume = *v;
    r->owned = NULL;
    if (!info->prefilter) return RB_OK;
    size_t count = rb_volume_count(v);
    if ((r->owned = malloc(count * sizeof(float)))) memcpy(r->owned, v->samples, count * sizeof(float));
    if (!r->owned || info->prefilter(r->owned, v->n)) {
        rb_reconstruction_release(r);
        rb_error("out of memory for the prefiltered coefficients of %zu samples", count);
        return RB_ERR_RUNTIME;
    }
    r->volume.samples = r->owned;
    rb_filter_parse(info->kernel_filter, &r->filter);
    return RB_OK;
}

void rb_reconstruction_release(rb_reconstruction *r)
{
    free(r->owned);
    r->owned = NULL;
}
