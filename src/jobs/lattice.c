#include "jobs/lattice.h"

#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "jobs/probe.h"
#include "jobs/reconstruction.h"
#include "rng.h"
#include "catalogue/lattice.h"
#include "catalogue/volume.h"

#include <math.h>
#include <stdlib.h>

rb_lattice_options rb_lattice_defaults(void)
{
    return (rb_lattice_options){.n_lo = 20, .n_hi = 80, .n_step = 4, .box = 0.4,
                                .points = 1u << 18, .seed = 1, .storage = {RB_STORE_F32, 0}};
}

void rb_lattice_write_header(FILE *fp)
{
    rb_columns_write_header(fp, RB_TABLE_LATTICE);
}

static void write_row(FILE *fp, const rb_filter *f, const rb_storage *s, const rb_lattice_row *r)
{
    char storage[64];
    rb_storage_format(s, storage, sizeof storage);
    rb_filter_write_columns(fp, f);
    fprintf(fp, ",%d,", r->n);
    rb_csv_number(fp, r->spacing);
    fprintf(fp, ",%s", storage);
    const double v[] = {r->bits, r->rms_error, r->max_error, r->grad_rms_error, r->grad_max_error};
    rb_csv_numbers(fp, v, RB_COUNT(v));
    fprintf(fp, ",%s,%zu\n", rb_lattice(r->lattice)->name, r->samples);
}

/* The errors of one reconstruction against the truth (value, gradient) at the points. */
static void errors(const float *out, const double *truth, size_t count, rb_lattice_row *r)
{
    double sum = 0, gsum = 0;
    r->max_error = r->grad_max_error = 0;
    for (size_t i = 0; i < count; i++) {
        const float *o = out + 4 * i;
        const double *t = truth + 4 * i;
        double e = fabs(o[0] - t[0]), g2 = 0;
        for (int a = 1; a < 4; a++) g2 += (o[a] - t[a]) * (o[a] - t[a]);
        sum += e * e;
        gsum += g2;
        if (e > r->max_error) r->max_error = e;
        if (sqrt(g2) > r->grad_max_error) r->grad_max_error = sqrt(g2);
    }
    r->rms_error = sqrt(sum / count);
    r->grad_rms_error = sqrt(gsum / count);
}

int rb_lattice_volume(int n, rb_volume *v)
{
    char spec[64];
    snprintf(spec, sizeof spec, "ml:n=%d", n);
    int st = rb_volume_parse(spec, v);
    if (!st && (st = rb_volume_load(v))) rb_volume_free(v);
    return st;
}

/* Each filter on its own lattice: ml:n=N for the CC families, the same signal on BCC or FCC
 * at about N^3 samples for the lattice families (rb_volume_on_lattice). */
static int study_lattice(rb_cl *cl, const rb_filter *filters, int count, int n,
                         const rb_lattice_options *o, const double *xyz, const double *truth,
                         float *out, FILE *fp)
{
    rb_volume cc;
    int st = rb_lattice_volume(n, &cc);
    for (int kind = 0; kind < RB_LATTICE_KINDS && !st; kind++) {
        rb_volume v = cc;
        double bits;
        int on = 0;
        for (int i = 0; i < count; i++) on |= rb_family_lattice(filters[i].family) == kind;
        if (!on) continue;
        if (kind != RB_LATTICE_CC && ((st = rb_volume_on_lattice(&cc, kind, &v)) || (st = rb_volume_load(&v))))
            break;
        st = rb_storage_apply(&o->storage, v.samples, v.n, rb_lattice_cosets(kind), &bits);
        for (int i = 0; i < count && !st; i++) {
            if (rb_family_lattice(filters[i].family) != kind) continue;
            rb_reconstruction recon;
            if ((st = rb_reconstruction_make(&recon, &v, &filters[i], RB_EDGE_ZERO))) break;
            rb_probe_job job = {.recon = &recon};
            rb_lattice_row r = {v.n[0], v.spacing[0], 0, 0, 0, 0, bits, kind, rb_volume_count(&v)};
            st = rb_probe_device(cl, &job, xyz, o->points, out);
            rb_reconstruction_release(&recon);
            if (st) break;
            errors(out, truth, o->points, &r);
            write_row(fp, &filters[i], &o->storage, &r);
        }
        if (kind != RB_LATTICE_CC) rb_volume_free(&v);
    }
    if (!st) rb_volume_free(&cc);
    return st;
}

int rb_lattice_study(rb_cl *cl, const rb_filter *filters, int count, const rb_lattice_options *o,
                     FILE *fp)
{
    size_t n = o->points;
    double *xyz = malloc(n * 3 * sizeof *xyz), *truth = malloc(n * 4 * sizeof *truth);
    float *out = malloc(n * 4 * sizeof *out);
    int st = xyz && truth && out ? RB_OK : RB_ERR_RUNTIME;
    if (st) rb_error("out of memory for %zu lattice-study points", n);
    rb_volume ml;
    if (!st && !(st = rb_volume_parse("ml", &ml))) {
        rb_rng rng = {o->seed};
        for (size_t i = 0; i < n; i++) {
            double *p = xyz + 3 * i;
            for (int a = 0; a < 3; a++) p[a] = rb_rng_uniform(&rng, -o->box, o->box);
            truth[4 * i] = rb_volume_truth(&ml, p[0], p[1], p[2], truth + 4 * i + 1);
        }
    }
    double t0 = rb_seconds();
    for (int size = o->n_lo; !st && size <= o->n_hi; size += o->n_step) {
        fprintf(stderr, "lattice n=%d: %d filters, %.1f s elapsed\n", size, count, rb_seconds() - t0);
        st = study_lattice(cl, filters, count, size, o, xyz, truth, out, fp);
    }
    free(xyz);
    free(truth);
    free(out);
    return st;
}
