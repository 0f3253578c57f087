#include "catalogue/volume.h"

#include "common.h"
#include "kernels/signals.h"
#include "catalogue/lattice.h"
#include "catalogue/spec.h"
#include "io/number.h"
#include "io/nrrd.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const layouts[] = {"cell", "endpoints", "corner"};
static const char *const raw_types[] = {"u8", "u16", "f32"};
static const size_t raw_bytes[] = {1, 2, 4};

static int parse_choice(const char *text, const char *key, const char *spec,
                        const char *const *names, int count, const char *allowed, int *out)
{
    for (int i = 0; i < count; i++) {
        if (strcmp(text, names[i]) == 0) {
            *out = i;
            return RB_OK;
        }
    }
    rb_error("bad value '%s' for %s in '%s' (allowed: %s)", text, key, spec, allowed);
    return RB_ERR_INPUT;
}

/* A number key with its default, required to satisfy lo < v <= hi. */
static int take_number(rb_spec *s, const char *key, double def, double lo, double hi,
                       double *out)
{
    const char *text = rb_spec_take(s, key);
    *out = def;
    if (!text) return RB_OK;
    if (rb_parse_double(text, key, s->text, out)) return RB_ERR_INPUT;
    if (!(*out > lo && *out <= hi)) {
        rb_error("%s=%s out of range in '%s' (allowed: %g < %s <= %g)", key, text, s->text, lo,
                 key, hi);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

static int take_size(rb_spec *s, rb_volume *v)
{
    const char *text = rb_spec_take(s, "n");
    long n = 40;
    if (text && rb_parse_int(text, "n", s->text, 2, RB_VOLUME_MAX_N, &n)) return RB_ERR_INPUT;
    v->n[0] = v->n[1] = v->n[2] = (int)n;
    return RB_OK;
}

/* The lattice in the world box [-1, 1]^3: cell-centred x_i = -1 + (i + 1/2) 2/n (the paper's),
 * endpoints x_i = -1 + 2i/(n - 1), or from the corner x_i = -1 + 2i/n (mkvol's placement). */
static void place_lattice(rb_volume *v)
{
    for (int a = 0; a < 3; a++) {
        v->spacing[a] = 2.0 / (v->n[a] - (v->layout == RB_LAYOUT_ENDPOINTS));
        v->origin[a] = -1 + (v->layout == RB_LAYOUT_CELL ? v->spacing[a] / 2 : 0);
    }
}

static int parse_ml(rb_spec *s, rb_volume *v)
{
    const char *layout = rb_spec_take(s, "layout"), *lattice = rb_spec_take(s, "lattice");
    if (take_size(s, v) || take_number(s, "fm", 6, 0, 1e6, &v->fm) ||
        take_number(s, "alpha", 0.25, -1, 1e6, &v->alpha))
        return RB_ERR_INPUT;
    if (layout && parse_choice(layout, "layout", s->text, layouts, 3, "cell|endpoints|corner",
                               &v->layout))
        return RB_ERR_INPUT;
    if (lattice && rb_lattice_parse(lattice, "lattice", s->text, &v->lattice_kind))
        return RB_ERR_INPUT;
    v->iso = 0.5;
    return rb_spec_check_used(s, "n, fm, alpha, layout, lattice");
}

static int parse_cube(rb_spec *s, rb_volume *v)
{
    if (take_size(s, v) || take_number(s, "side", 1, 0, 2, &v->side)) return RB_ERR_INPUT;
    v->iso = 0.5;
    return rb_spec_check_used(s, "n, side");
}

static int parse_raw_size(const char *text, const char *spec, rb_volume *v)
{
    char copy[64];
    if (!text || strlen(text) >= sizeof copy) {
        rb_error("raw volume needs n=NX,NY,NZ in '%s'", spec);
        return RB_ERR_INPUT;
    }
    strcpy(copy, text);
    char *rest = copy;
    for (int a = 0; a < 3; a++) {
        char *field = rest, *comma = strchr(rest, ',');
        if ((a < 2) != (comma != NULL)) {
            rb_error("bad n='%s' in '%s' (expected three sizes NX,NY,NZ)", text, spec);
            return RB_ERR_INPUT;
        }
        if (comma) { *comma = '\0'; rest = comma + 1; }
        long n;
        if (rb_parse_int(field, "n", spec, 1, RB_RAW_MAX_N, &n)) return RB_ERR_INPUT;
        v->n[a] = (int)n;
    }
    return RB_OK;
}

/* The file must hold exactly NX*NY*NZ values of the type: a mismatch means wrong sizes. */
static int check_raw_length(rb_volume *v, const char *spec)
{
    struct stat st;
    if (stat(v->path, &st) != 0 || !S_ISREG(st.st_mode)) {
        rb_error("raw volume file '%s' not found or not a regular file (in '%s')", v->path, spec);
        return RB_ERR_INPUT;
    }
    uint64_t need = (uint64_t)v->n[0] * v->n[1] * v->n[2] * raw_bytes[v->type];
    if ((uint64_t)st.st_size != need) {
        rb_error("raw volume '%s' has %lld bytes but n=%d,%d,%d type=%s needs %llu", v->path,
                 (long long)st.st_size, v->n[0], v->n[1], v->n[2], raw_types[v->type],
                 (unsigned long long)need);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* A file volume's path= into v->path; `needs` says what the kind needs when it is missing. */
static int take_path(rb_spec *s, const char *kind, const char *needs, rb_volume *v)
{
    const char *path = rb_spec_take(s, "path");
    if (!path) {
        rb_error("%s volume needs %s in '%s'", kind, needs, s->text);
        return RB_ERR_INPUT;
    }
    if (strlen(path) >= sizeof v->path) {
        rb_error("%s volume path too long in '%s'", kind, s->text);
        return RB_ERR_INPUT;
    }
    strcpy(v->path, path);
    return RB_OK;
}

static int parse_raw(rb_spec *s, rb_volume *v)
{
    static const char needs[] = "path=FILE, n=NX,NY,NZ and type=u8|u16|f32";
    const char *type = rb_spec_take(s, "type");
    if (take_path(s, "raw", needs, v)) return RB_ERR_INPUT;
    if (!type) {
        rb_error("raw volume needs %s in '%s'", needs, s->text);
        return RB_ERR_INPUT;
    }
    if (parse_raw_size(rb_spec_take(s, "n"), s->text, v) ||
        parse_choice(type, "type", s->text, raw_types, 3, "u8|u16|f32", &v->type) ||
        rb_spec_check_used(s, "path, n, type"))
        return RB_ERR_INPUT;
    v->iso = NAN;
    return check_raw_length(v, s->text);
}

/* The lattice and its place in the world from the header (not the box [-1, 1]^3). */
static int parse_nrrd(rb_spec *s, rb_volume *v)
{
    if (take_path(s, "nrrd", "path=FILE", v) || rb_spec_check_used(s, "path")) return RB_ERR_INPUT;
    rb_nrrd h;
    int st = rb_nrrd_open(v->path, RB_RAW_MAX_N, &h);
    if (st) return st;
    memcpy(v->n, h.n, sizeof v->n);
    v->lattice_kind = h.lattice_kind;
    v->n[2] /= rb_lattice(v->lattice_kind)->cosets; /* a coset's: the file's holds them all */
    memcpy(v->origin, h.origin, sizeof v->origin);
    memcpy(v->spacing, h.spacing, sizeof v->spacing);
    v->iso = NAN;
    return RB_OK;
}

static int read_raw(rb_volume *v);
static int read_nrrd(rb_volume *v);

/* The kinds by RB_VOLUME_*: the name a spec gives, its parser, whether it fills the world box
 * [-1, 1]^3 (nrrd lies where its header says), and the reader of a volume from a file (NULL:
 * sampled here). */
static const struct {
    const char *name;
    int (*parse)(rb_spec *s, rb_volume *v);
    int in_box;
    int (*read)(rb_volume *v);
} kinds[] = {
    [RB_VOLUME_ML] = {"ml", parse_ml, 1, NULL},
    [RB_VOLUME_CUBE] = {"cube", parse_cube, 1, NULL},
    [RB_VOLUME_RAW] = {"raw", parse_raw, 1, read_raw},
    [RB_VOLUME_NRRD] = {"nrrd", parse_nrrd, 0, read_nrrd},
};

int rb_volume_parse(const char *text, rb_volume *v)
{
    rb_spec s;
    memset(v, 0, sizeof *v);
    if (rb_spec_split(text, "volume", &s)) return RB_ERR_INPUT;
    for (size_t k = 0; k < RB_COUNT(kinds); k++) {
        if (strcmp(s.name, kinds[k].name) != 0) continue;
        v->kind = (int)k;
        int st = kinds[k].parse(&s, v);
        if (st == RB_OK && kinds[k].in_box) place_lattice(v);
        return st;
    }
    char known[64] = "";
    for (size_t k = 0; k < RB_COUNT(kinds); k++)
        snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", k ? ", " : "",
                 kinds[k].name);
    rb_error("unknown volume '%s' in '%s' (known: %s)", s.name, text, known);
    return RB_ERR_INPUT;
}

void rb_volume_format(const rb_volume *v, char *buf, size_t size)
{
    char a[32], b[32];
    switch (v->kind) {
    case RB_VOLUME_ML:
        rb_format_double(a, sizeof a, v->fm);
        rb_format_double(b, sizeof b, v->alpha);
        snprintf(buf, size, "ml:n=%d,fm=%s,alpha=%s%s%s%s%s", v->n[0], a, b,
                 v->layout ? ",layout=" : "", v->layout ? layouts[v->layout] : "",
                 v->lattice_kind ? ",lattice=" : "",
                 v->lattice_kind ? rb_lattice(v->lattice_kind)->name : "");
        break;
    case RB_VOLUME_CUBE:
        rb_format_double(a, sizeof a, v->side);
        snprintf(buf, size, "cube:n=%d,side=%s", v->n[0], a);
        break;
    case RB_VOLUME_NRRD:
        snprintf(buf, size, "nrrd:path=%s", v->path);
        break;
    default:
        snprintf(buf, size, "raw:path=%s,n=%d,%d,%d,type=%s", v->path, v->n[0], v->n[1], v->n[2],
                 raw_types[v->type]);
    }
}

size_t rb_volume_count(const rb_volume *v)
{
    return (size_t)rb_lattice(v->lattice_kind)->cosets * v->n[0] * v->n[1] * v->n[2];
}

int rb_volume_on_lattice(const rb_volume *v, int kind, rb_volume *out)
{
    char spec[4200], fm[32], alpha[32];
    rb_volume_format(v, spec, sizeof spec);
    if (v->kind != RB_VOLUME_ML) {
        rb_error("'%s' has its own lattice: only an ml volume is sampled on the %s lattice "
                 "(allowed: ml[:...])", spec, rb_lattice(kind)->name);
        return RB_ERR_INPUT;
    }
    int n = (int)lround(cbrt((double)rb_volume_count(v) / rb_lattice_cosets(kind)));
    rb_format_double(fm, sizeof fm, v->fm);
    rb_format_double(alpha, sizeof alpha, v->alpha);
    snprintf(spec, sizeof spec, "ml:n=%d,fm=%s,alpha=%s,layout=%s,lattice=%s", n < 2 ? 2 : n, fm,
             alpha, layouts[v->layout], rb_lattice(kind)->name);
    return rb_volume_parse(spec, out);
}

double rb_volume_coord(const rb_volume *v, int a, int i) { return v->origin[a] + i * v->spacing[a]; }

void rb_volume_point(const rb_volume *v, size_t s, double x[3])
{
    size_t grid = (size_t)v->n[0] * v->n[1] * v->n[2], i = s % grid;
    size_t index[3] = {i % v->n[0], i / v->n[0] % v->n[1], i / ((size_t)v->n[0] * v->n[1])};
    for (int a = 0; a < 3; a++)
        x[a] = v->origin[a] + (index[a] + rb_coset_offset(v->lattice_kind, (int)(s / grid), a)) *
                                  v->spacing[a];
}

int rb_volume_has_truth(const rb_volume *v)
{
    return v->kind != RB_VOLUME_RAW && v->kind != RB_VOLUME_NRRD;
}

int rb_volume_signal(const rb_volume *v, double p[2])
{
    int cube = v->kind == RB_VOLUME_CUBE;
    p[0] = cube ? v->side : v->fm;
    p[1] = cube ? 0 : v->alpha;
    return cube ? RB_SIGNAL_CUBE : RB_SIGNAL_ML;
}

double rb_volume_truth(const rb_volume *v, double x, double y, double z, double *grad)
{
    double p[2];
    int signal = rb_volume_signal(v, p);
    return rb_signal_value(signal, p[0], p[1], x, y, z, grad);
}

/* Little-endian u8/u16/f32 values into floats, in data units (no rescaling). */
static int read_raw(rb_volume *v)
{
    size_t count = rb_volume_count(v), bytes = raw_bytes[v->type];
    unsigned char *raw = malloc(count * bytes);
    FILE *fp = fopen(v->path, "rb");
    int ok = raw && fp && fread(raw, bytes, count, fp) == count;
    if (fp) fclose(fp);
    if (!ok) {
        free(raw);
        rb_error("cannot read raw volume '%s'", v->path);
        return RB_ERR_RUNTIME;
    }
    for (size_t i = 0; i < count; i++) {
        const unsigned char *b = raw + i * bytes;
        if (v->type == RB_RAW_U8) {
            v->samples[i] = b[0];
        } else if (v->type == RB_RAW_U16) {
            v->samples[i] = (float)(b[0] | b[1] << 8);
        } else {
            uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                         (uint32_t)b[3] << 24;
            memcpy(&v->samples[i], &u, 4);
        }
    }
    free(raw);
    return RB_OK;
}

static int read_nrrd(rb_volume *v)
{
    rb_nrrd h; /* read again: the file is the truth, and the spec holds only its path */
    int st = rb_nrrd_open(v->path, RB_RAW_MAX_N, &h);
    if (!st && (h.n[0] != v->n[0] || h.n[1] != v->n[1] ||
                h.n[2] != v->n[2] * rb_lattice(v->lattice_kind)->cosets ||
                h.lattice_kind != v->lattice_kind)) {
        rb_error("NRRD '%s' changed since it was opened", v->path);
        st = RB_ERR_INPUT;
    }
    return st ? st : rb_nrrd_read(&h, v->samples);
}

/* A file's samples must be finite: one NaN or infinity would reach every answer, silently. */
static int check_finite(const rb_volume *v)
{
    size_t count = rb_volume_count(v), bad = 0, first = 0;
    for (size_t i = 0; i < count; i++)
        if (!isfinite(v->samples[i]) && bad++ == 0) first = i;
    if (!bad) return RB_OK;
    float s = v->samples[first];
    size_t plane = (size_t)v->n[0] * v->n[1];
    rb_error("%s '%s': sample (%zu, %zu, %zu) is %s (%zu of %zu samples are not finite); a "
             "volume must hold finite numbers (within float's range)", kinds[v->kind].name,
             v->path, first % v->n[0], first % plane / v->n[0], first / plane,
             isnan(s) ? "nan" : s > 0 ? "inf" : "-inf", bad, count);
    return RB_ERR_INPUT;
}

int rb_volume_load(rb_volume *v)
{
    v->samples = malloc(rb_volume_count(v) * sizeof(float));
    if (!v->samples) {
        rb_error("out of memory for a %dx%dx%d volume", v->n[0], v->n[1], v->n[2]);
        return RB_ERR_RUNTIME;
    }
    if (kinds[v->kind].read) {
        int st = kinds[v->kind].read(v);
        return st ? st : check_finite(v);
    }
    double x[3], grad[3];
    for (size_t s = 0; s < rb_volume_count(v); s++) {
        rb_volume_point(v, s, x);
        v->samples[s] = (float)rb_volume_truth(v, x[0], x[1], x[2], grad);
    }
    return RB_OK;
}

void rb_volume_free(rb_volume *v)
{
    free(v->samples);
    v->samples = NULL;
}
