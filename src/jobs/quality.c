#include "jobs/quality.h"

#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "jobs/probe.h"
#include "rng.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


rb_quality_options rb_quality_defaults(void)
{
    rb_quality_options o = {.box = 0.7, .value_points = 1u << 20, .surface_points = 1u << 16,
                            .seed = 1, .camera = rb_camera_default()};
    o.camera.width = o.camera.height = 256;
    return o;
}

size_t rb_isosurface_points(const rb_volume *v, double box, size_t count, unsigned long long seed,
                            double *xyz)
{
    rb_rng rng = {seed};
    size_t n = 0;
    for (size_t tries = 0; n < count && tries < 20 * count; tries++) {
        double p[3], g[3];
        for (int a = 0; a < 3; a++) p[a] = rb_rng_uniform(&rng, -box, box);
        int ok = 0;
        for (int it = 0; it < 50 && !ok; it++) {
            double r = rb_volume_truth(v, p[0], p[1], p[2], g) - v->iso;
            double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
            if (g2 < 1e-12) break;
            if (fabs(r) < 1e-12) ok = 1;
            else
                for (int a = 0; a < 3; a++) p[a] -= r * g[a] / g2;
        }
        if (!ok || fabs(p[0]) > box || fabs(p[1]) > box || fabs(p[2]) > box) continue;
        memcpy(xyz + 3 * n++, p, sizeof p);
    }
    return n;
}

static void *alloc(size_t n, size_t size, int *st)
{
    void *p = *st ? NULL : malloc(n * size);
    if (!p && !*st) *st = rb_no_memory("the quality reference");
    return p;
}

static int inside_box(const double *p, double box)
{
    return fabs(p[0]) <= box && fabs(p[1]) <= box && fabs(p[2]) <= box;
}

/* Pixels whose analytic hit lies in the interior box: there the lattice's outer walls (zero
 * padding) do not enter the comparison. */
static void build_mask(rb_quality_ctx *ctx, const rb_render_job *job)
{
    const rb_camera *c = &job->camera;
    for (int j = 0; j < c->height; j++)
        for (int i = 0; i < c->width; i++) {
            size_t k = (size_t)j * c->width + i;
            double o[3], d[3], p[3];
            rb_render_ray(job, i, j, o, d);
            for (int a = 0; a < 3; a++) p[a] = o[a] + ctx->exact[k].t * d[a];
            ctx->mask[k] = ctx->exact[k].kind != RB_MISS && inside_box(p, ctx->opt.box);
        }
}

int rb_quality_init(rb_quality_ctx *ctx, rb_cl *cl, const rb_volume *v,
                    const rb_quality_options *opt)
{
    int st = RB_OK;
    memset(ctx, 0, sizeof *ctx);
    ctx->cl = cl;
    ctx->volume = v;
    ctx->opt = *opt;
    if (v->kind != RB_VOLUME_ML) {
        rb_error("quality measures need the ml volume (its analytic signal and gradient)");
        return RB_ERR_INPUT;
    }
    size_t n = opt->value_points, pixels = (size_t)opt->camera.width * opt->camera.height;
    ctx->points = alloc(3 * n, sizeof(double), &st);
    ctx->truth = alloc(n, sizeof(double), &st);
    if (opt->gradient_errors) ctx->truth_gradient = alloc(3 * n, sizeof(double), &st);
    ctx->surface = alloc(3 * opt->surface_points, sizeof(double), &st);
    ctx->normals = alloc(3 * opt->surface_points, sizeof(double), &st);
    ctx->exact = alloc(pixels, sizeof(rb_pixel), &st);
    ctx->exact_grey = alloc(pixels, 1, &st);
    ctx->mask = alloc(pixels, 1, &st);
    if (st) return st;
    rb_rng rng = {opt->seed};
    double g[3];
    for (size_t i = 0; i < n; i++) {
        double *p = ctx->points + 3 * i;
        for (int a = 0; a < 3; a++) p[a] = rb_rng_uniform(&rng, -opt->box, opt->box);
        ctx->truth[i] = rb_volume_truth(v, p[0], p[1], p[2], g);
        if (ctx->truth_gradient) memcpy(ctx->truth_gradient + 3 * i, g, sizeof g);
    }
    ctx->nsurface = rb_isosurface_points(v, opt->box, opt->surface_points, opt->seed + 1, ctx->surface);
    for (size_t i = 0; i < ctx->nsurface; i++) {
        const double *p = ctx->surface + 3 * i;
        rb_volume_truth(v, p[0], p[1], p[2], ctx->normals + 3 * i);
    }
    rb_reconstruction exact;
    rb_render_job job = {&exact, v->iso, opt->camera, 0, NULL};
    if ((st = rb_reconstruction_make(&exact, v, NULL, RB_EDGE_ZERO))) return st;
    st = rb_render(cl, &job, ctx->exact);
    if (st == RB_OK) {
        rb_render_grey(ctx->exact, pixels, ctx->exact_grey);
        build_mask(ctx, &job);
    }
    rb_reconstruction_release(&exact);
    return st;
}

void rb_quality_release(rb_quality_ctx *ctx)
{
    free(ctx->points);
    free(ctx->truth);
    free(ctx->truth_gradient);
    free(ctx->surface);
    free(ctx->normals);
    free(ctx->exact);
    free(ctx->exact_grey);
    free(ctx->mask);
    memset(ctx, 0, sizeof *ctx);
}

/* The value error at the value points; with truth_gradient, the gradient error too (a probe of
 * value and gradient, else of the value alone). */
static int value_error(rb_quality_ctx *ctx, const rb_reconstruction *r, rb_quality *q)
{
    const double *tg = ctx->truth_gradient;
    size_t n = ctx->opt.value_points, per_point = r->exact || tg ? 4 : 1;
    float *out = malloc(n * per_point * sizeof(float));
    if (!out) return rb_no_memory("the value errors");
    rb_probe_job job = {.recon = r, .value_only = !tg};
    int st = rb_probe_device(ctx->cl, &job, ctx->points, n, out);
    double sum = 0, max = 0, gsum = 0;
    for (size_t i = 0; st == RB_OK && i < n; i++) {
        const float *o = out + per_point * i;
        double e = fabs(o[0] - ctx->truth[i]);
        sum += e * e;
        if (e > max) max = e;
        for (int a = 0; tg && a < 3; a++) gsum += (o[1 + a] - tg[3 * i + a]) * (o[1 + a] - tg[3 * i + a]);
    }
    q->rms_error = sqrt(sum / n);
    q->max_error = max;
    q->grad_rms_error = sqrt(gsum / n);
    free(out);
    return st;
}


void rb_gradient_angles(const float *out, const double *normals, size_t n, double *angle,
                        double *mean, double *p95)
{
    double sum = 0;
    size_t directed = 0; /* points whose reconstructed gradient is not zero */
    for (size_t i = 0; i < n; i++) {
        const double *t = normals + 3 * i;
        const float *g = out + 4 * i + 1;
        double dot = g[0] * t[0] + g[1] * t[1] + g[2] * t[2];
        double ng = sqrt((double)g[0] * g[0] + (double)g[1] * g[1] + (double)g[2] * g[2]);
        double nt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        double c = ng > 0 ? dot / (ng * nt) : -1; /* a zero gradient: the worst, 180 degrees */
        directed += ng > 0;
        angle[i] = acos(c > 1 ? 1 : (c < -1 ? -1 : c)) * 180 / RB_PI;
        sum += angle[i];
    }
    *mean = *p95 = NAN; /* none, or a piecewise-constant filter: no angle to measure */
    if (n && directed) {
        rb_sort_doubles(angle, n);
        *mean = sum / n;
        *p95 = angle[(size_t)ceil(0.95 * n) - 1];
    }
}

/* Angle between reconstructed and true gradient at points on the true isosurface. */
static int angle_error(rb_quality_ctx *ctx, const rb_reconstruction *r, rb_quality *q)
{
    size_t n = ctx->nsurface;
    float *out = malloc((n ? n : 1) * 4 * sizeof(float));
    double *angle = malloc((n ? n : 1) * sizeof(double));
    int st = out && angle ? RB_OK : rb_no_memory("the gradient errors");
    rb_probe_job job = {.recon = r};
    if (st == RB_OK) st = rb_probe_device(ctx->cl, &job, ctx->surface, n, out);
    if (st == RB_OK && n) rb_gradient_angles(out, ctx->normals, n, angle, &q->angle_mean_deg, &q->angle_p95_deg);
    free(out);
    free(angle);
    return st;
}

static int image_error(rb_quality_ctx *ctx, const rb_reconstruction *r, rb_quality *q)
{
    const rb_camera *c = &ctx->opt.camera;
    size_t pixels = (size_t)c->width * c->height, counted = 0, mismatched = 0;
    rb_pixel *img = malloc(pixels * sizeof *img);
    unsigned char *grey = malloc(pixels);
    int st = img && grey ? RB_OK : rb_no_memory("the image errors");
    rb_render_job job = {r, ctx->volume->iso, *c, 0, NULL};
    if (st == RB_OK) st = rb_render(ctx->cl, &job, img);
    double sum = 0;
    for (size_t k = 0; st == RB_OK && k < pixels; k++) {
        if (!ctx->mask[k]) continue;
        rb_render_grey(img + k, 1, grey + k);
        double d = (double)grey[k] - ctx->exact_grey[k];
        sum += d * d;
        mismatched += img[k].kind != ctx->exact[k].kind;
        counted++;
    }
    q->image_rms = counted ? sqrt(sum / counted) : 0;
    q->mask_mismatch = counted ? (double)mismatched / counted : 0;
    free(img);
    free(grey);
    return st;
}

int rb_quality_measure(rb_quality_ctx *ctx, const rb_reconstruction *r, rb_quality *q)
{
    int st;
    memset(q, 0, sizeof *q);
    if ((st = value_error(ctx, r, q)) || (st = angle_error(ctx, r, q)) ||
        (st = image_error(ctx, r, q)))
        return st;
    return RB_OK;
}

void rb_quality_write_header(FILE *fp)
{
    rb_columns_write_header(fp, RB_TABLE_QUALITY);
}

void rb_quality_write_row(FILE *fp, const rb_filter *f, const rb_volume *v, int gradient,
                          const rb_storage *storage, double bits, const rb_quality *q)
{
    char volume[4200];
    rb_volume_format(v, volume, sizeof volume);
    if (f) rb_filter_write_columns(fp, f);
    else fputs("exact,exact", fp);
    fputc(',', fp);
    rb_csv_field(fp, volume);
    char stored[64];
    rb_storage_format(storage, stored, sizeof stored);
    fprintf(fp, ",%s,%s,", rb_gradient_names[gradient], stored);
    rb_csv_number(fp, bits);
    const double values[] = {q->rms_error,      q->max_error, q->angle_mean_deg,
                             q->angle_p95_deg, q->image_rms, q->mask_mismatch};
    rb_csv_numbers(fp, values, RB_COUNT(values));
    fputc('\n', fp);
}
