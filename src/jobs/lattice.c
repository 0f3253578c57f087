#include "jobs/lattice.h"

#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "jobs/probe.h"
#include "jobs/quality.h"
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
    const double v[] = {r->bits,           r->rms_error,      r->max_error,    r->grad_rms_error,
                        r->grad_max_error, r->angle_mean_deg, r->angle_p95_deg};
    rb_csv_numbers(fp, v, RB_COUNT(v));
    fprintf(fp, ",%s,%zu\n", rb_lattice(r->lattice)->name, r->samples);
}

/* The study's points: seeded in the box with the true value and gradient (4 doubles a point),
 * and on the true isosurface with its normal; room for one probe of either. */
typedef struct {
    size_t count, surface_count;
    double *xyz, *truth, *surface, *normals, *angle;
    float *out;
} study_points;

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

/* The errors of one filter's reconstruction: value and gradient at the points, the gradient's
 * angle on the isosurface. */
static int measure(rb_cl *cl, const rb_reconstruction *recon, const study_points *p, rb_lattice_row *r)
{
    rb_probe_job job = {.recon = recon};
    int st = rb_probe_device(cl, &job, p->xyz, p->count, p->out);
    if (st) return st;
    errors(p->out, p->truth, p->count, r);
    if ((st = rb_probe_device(cl, &job, p->surface, p->surface_count, p->out))) return st;
    rb_gradient_angles(p->out, p->normals, p->surface_count, p->angle, &r->angle_mean_deg, &r->angle_p95_deg);
    return RB_OK;
}

/* Each filter on its own lattice: ml:n=N for the CC families, the same signal on BCC or FCC
 * at about N^3 samples for the lattice families (rb_volume_on_lattice). */
static int study_lattice(rb_cl *cl, const rb_filter *filters, int count, int n,
                         const rb_lattice_options *o, const study_points *p, FILE *fp)
{
    rb_volume cc;
    int st = rb_lattice_volume(n, &cc), loaded = !st;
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
            rb_lattice_row r = {.n = v.n[0], .spacing = v.spacing[0], .bits = bits, .lattice = kind,
                                .samples = rb_volume_count(&v)};
            st = measure(cl, &recon, p, &r);
            rb_reconstruction_release(&recon);
            if (st) break;
            write_row(fp, &filters[i], &o->storage, &r);
        }
        if (kind != RB_LATTICE_CC) rb_volume_free(&v);
    }
    if (loaded) rb_volume_free(&cc);
    return st;
}

static void points_free(study_points *p)
{
    free(p->xyz), free(p->truth), free(p->surface), free(p->normals), free(p->angle), free(p->out);
}

/* The seeded points and the truth there; RB_ERR_RUNTIME out of memory. */
static int points_make(const rb_lattice_options *o, study_points *p)
{
    size_t n = o->points, s = n / 8 ? n / 8 : 1;
    p->count = n;
    p->xyz = malloc(n * 3 * sizeof *p->xyz), p->truth = malloc(n * 4 * sizeof *p->truth);
    p->surface = malloc(s * 3 * sizeof *p->surface), p->normals = malloc(s * 3 * sizeof *p->normals);
    p->angle = malloc(s * sizeof *p->angle), p->out = malloc(n * 4 * sizeof *p->out);
    if (!(p->xyz && p->truth && p->surface && p->normals && p->angle && p->out)) {
        rb_error("out of memory for %zu lattice-study points", n);
        return RB_ERR_RUNTIME;
    }
    rb_volume ml;
    int st = rb_volume_parse("ml", &ml);
    if (st) return st;
    rb_rng rng = {o->seed};
    for (size_t i = 0; i < n; i++) {
        double *x = p->xyz + 3 * i;
        for (int a = 0; a < 3; a++) x[a] = rb_rng_uniform(&rng, -o->box, o->box);
        p->truth[4 * i] = rb_volume_truth(&ml, x[0], x[1], x[2], p->truth + 4 * i + 1);
    }
    p->surface_count = rb_isosurface_points(&ml, o->box, s, o->seed + 1, p->surface);
    for (size_t i = 0; i < p->surface_count; i++) {
        const double *x = p->surface + 3 * i;
        rb_volume_truth(&ml, x[0], x[1], x[2], p->normals + 3 * i);
    }
    return RB_OK;
}

int rb_lattice_study(rb_cl *cl, const rb_filter *filters, int count, const rb_lattice_options *o,
                     FILE *fp)
{
    study_points p = {0};
    int st = points_make(o, &p);
    double t0 = rb_seconds();
    for (int size = o->n_lo; !st && size <= o->n_hi; size += o->n_step) {
        fprintf(stderr, "lattice n=%d: %d filters, %.1f s elapsed\n", size, count, rb_seconds() - t0);
        st = study_lattice(cl, filters, count, size, o, &p, fp);
    }
    points_free(&p);
    return st;
}
