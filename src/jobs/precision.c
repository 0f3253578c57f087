#include "jobs/precision.h"

#include "common.h"
#include "io/columns.h"
#include "io/csv.h"
#include "jobs/lattice.h"
#include "jobs/reconstruction.h"
#include "jobs/render.h"
#include "catalogue/volume.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int rb_precision_default_storages(rb_storage *s)
{
    static const rb_storage list[] = {
        {RB_STORE_F32, 0},          {RB_STORE_U16, 0},          {RB_STORE_U8, 0},
        {RB_STORE_ZFP_RATE, 1},     {RB_STORE_ZFP_RATE, 2},     {RB_STORE_ZFP_RATE, 4},
        {RB_STORE_ZFP_RATE, 8},     {RB_STORE_ZFP_RATE, 16},    {RB_STORE_ZFP_ACCURACY, 1e-1},
        {RB_STORE_ZFP_ACCURACY, 1e-2}, {RB_STORE_ZFP_ACCURACY, 1e-3},
        {RB_STORE_ZFP_ACCURACY, 1e-4}, {RB_STORE_ZFP_ACCURACY, 1e-5}};
    memcpy(s, list, sizeof list);
    return (int)RB_COUNT(list);
}

rb_precision_options rb_precision_defaults(void)
{
    rb_precision_options o = {.n_lo = 20, .n_hi = 80, .n_step = 4, .quality = rb_quality_defaults(),
                              .image_camera = rb_camera_default()};
    o.nstorages = rb_precision_default_storages(o.storages);
    o.quality.box = 0.4;
    o.quality.value_points = 1u << 16;
    o.quality.surface_points = 1u << 14;
    o.quality.camera.width = o.quality.camera.height = 128;
    o.quality.gradient_errors = 1;
    o.image_camera.width = o.image_camera.height = 256;
    return o;
}

void rb_precision_write_header(FILE *fp)
{
    rb_columns_write_header(fp, RB_TABLE_PRECISION);
}

/* The lattice's stored bits: bits a sample is the encoder's whole output over n^3. */
static long long total_bits(double bits, int n)
{
    return llround(bits * n * n * n);
}

/* One measured (lattice, storage, filter): what the front needs to find and redo it. */
typedef struct {
    int n, storage, filter;
    double total_bits, rms_error;
} row;

static void write_row(FILE *fp, const rb_filter *f, const rb_storage *s, int n, double bits,
                      const rb_quality *q)
{
    char storage[64];
    rb_storage_format(s, storage, sizeof storage);
    rb_filter_write_columns(fp, f);
    fprintf(fp, ",%d,%s,", n, storage);
    rb_csv_number(fp, bits);
    fprintf(fp, ",%lld", total_bits(bits, n)); /* a count: the encoder's bits, whole */
    const double v[] = {q->rms_error, q->max_error, q->grad_rms_error,
                        q->angle_mean_deg, q->image_rms};
    rb_csv_numbers(fp, v, RB_COUNT(v));
    fputc('\n', fp);
}

/* Every storage of one lattice, every filter of each: rows into fp and *rows. */
static int study_lattice(rb_quality_ctx *ctx, const rb_filter *filters, int count, int n,
                         const rb_precision_options *o, FILE *fp, row **rows)
{
    rb_volume v;
    int st = rb_lattice_volume(n, &v);
    if (st) return st;
    size_t bytes = rb_volume_count(&v) * sizeof(float);
    float *original = malloc(bytes);
    if (!original) st = rb_no_memory("the precision study's samples");
    else memcpy(original, v.samples, bytes);
    for (int s = 0; !st && s < o->nstorages; s++) {
        double bits;
        memcpy(v.samples, original, bytes);
        if ((st = rb_storage_apply(&o->storages[s], v.samples, v.n, rb_lattice_cosets(v.lattice_kind), &bits))) break;
        for (int i = 0; i < count && !st; i++) {
            rb_reconstruction recon;
            rb_quality q;
            if ((st = rb_reconstruction_make(&recon, &v, &filters[i], RB_EDGE_ZERO))) break;
            st = rb_quality_measure(ctx, &recon, &q);
            rb_reconstruction_release(&recon);
            if (st) break;
            write_row(fp, &filters[i], &o->storages[s], n, bits, &q);
            **rows = (row){n, s, i, (double)total_bits(bits, n), q.rms_error};
            (*rows)++;
        }
    }
    free(original);
    rb_volume_free(&v);
    return st;
}

static int by_bits_then_error(const void *pa, const void *pb)
{
    const row *a = pa, *b = pb;
    if (a->total_bits != b->total_bits) return a->total_bits < b->total_bits ? -1 : 1;
    return (a->rms_error > b->rms_error) - (a->rms_error < b->rms_error);
}

/* Sorts rows by total bits and keeps, in place, those more accurate than every cheaper one;
 * their count. */
static size_t pareto_front(row *rows, size_t count)
{
    qsort(rows, count, sizeof *rows, by_bits_then_error);
    size_t kept = 0;
    for (size_t i = 0; i < count; i++)
        if (kept == 0 || rows[i].rms_error < rows[kept - 1].rms_error) rows[kept++] = rows[i];
    return kept;
}

/* Characters other than [A-Za-z0-9._] as '-', for file names. */
static void file_word(const char *text, char *out, size_t size)
{
    size_t i = 0;
    for (; text[i] && i + 1 < size; i++) {
        char c = text[i];
        int plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_';
        out[i] = plain ? c : '-';
    }
    out[i] = '\0';
}

static int render_row(rb_cl *cl, const rb_filter *f, const rb_storage *s, int n,
                      const rb_precision_options *o)
{
    char spec[256], storage[64], fw[256], sw[64], path[4400];
    rb_filter_format(f, spec, sizeof spec);
    rb_storage_format(s, storage, sizeof storage);
    file_word(spec, fw, sizeof fw);
    file_word(storage, sw, sizeof sw);
    snprintf(path, sizeof path, "%s/precision-%s-n%d-%s.png", o->images, fw, n, sw);
    rb_volume v;
    rb_reconstruction recon;
    double bits;
    int st = rb_lattice_volume(n, &v);
    if (st) return st;
    size_t pixels = (size_t)o->image_camera.width * o->image_camera.height;
    rb_pixel *img = malloc(pixels * sizeof *img);
    if (!img) st = rb_no_memory("a precision image");
    if (!st && !(st = rb_storage_apply(s, v.samples, v.n, rb_lattice_cosets(v.lattice_kind), &bits)) &&
        !(st = rb_reconstruction_make(&recon, &v, f, RB_EDGE_ZERO))) {
        rb_render_job job = {&recon, v.iso, o->image_camera, 0, storage};
        if (!(st = rb_render(cl, &job, img)))
            st = rb_render_write_png(path, &job, img);
        rb_reconstruction_release(&recon);
    }
    free(img);
    rb_volume_free(&v);
    return st;
}

static int front_images(rb_cl *cl, const rb_filter *filters, const rb_precision_options *o,
                        row *rows, size_t count)
{
    int st = rb_make_folders(o->images, 1);
    if (st) return st;
    size_t front = pareto_front(rows, count);
    fprintf(stderr, "precision: %zu rows on the front of (total bits, RMS error), their images "
            "into %s\n", front, o->images);
    for (size_t i = 0; i < front && !st; i++)
        st = render_row(cl, &filters[rows[i].filter], &o->storages[rows[i].storage], rows[i].n, o);
    return st;
}

int rb_precision_study(rb_cl *cl, const rb_filter *filters, int count,
                       const rb_precision_options *o, FILE *fp)
{
    int sizes = (o->n_hi - o->n_lo) / o->n_step + 1;
    size_t total = (size_t)sizes * o->nstorages * count;
    row *rows = malloc(total * sizeof *rows), *next = rows;
    rb_volume ml;
    rb_quality_ctx ctx;
    int st = rows ? rb_lattice_volume(o->n_lo, &ml) : rb_no_memory("the precision study's rows");
    if (st) {
        free(rows);
        return st;
    }
    if (!(st = rb_quality_init(&ctx, cl, &ml, &o->quality))) {
        double t0 = rb_seconds();
        for (int n = o->n_lo; !st && n <= o->n_hi; n += o->n_step) {
            fprintf(stderr, "precision n=%d: %d storages x %d filters, %.1f s elapsed\n", n,
                    o->nstorages, count, rb_seconds() - t0);
            st = study_lattice(&ctx, filters, count, n, o, fp, &next);
        }
        if (!st && o->images) st = front_images(cl, filters, o, rows, (size_t)(next - rows));
    }
    rb_quality_release(&ctx);
    rb_volume_free(&ml);
    free(rows);
    return st;
}
