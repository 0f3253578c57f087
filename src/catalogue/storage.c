#include "catalogue/storage.h"

#include "common.h"
#include "catalogue/spec.h"
#include "io/number.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zfp.h>

#define ALLOWED "f32, u16, u8, zfp:rate=R (0 < R <= 32), zfp:accuracy=T (T > 0), " \
                "zfp:precision=P (1..32), zfp:reversible"

/* The ZFP modes: the spec key of each, its kind and its domain lo < v <= hi. */
static const struct {
    const char *key;
    int kind;
    double lo, hi;
} zfp_modes[] = {
    {"rate", RB_STORE_ZFP_RATE, 0, 32},
    {"accuracy", RB_STORE_ZFP_ACCURACY, 0, INFINITY},
    {"precision", RB_STORE_ZFP_PRECISION, 0, 32},
};

static const char *const plain[] = {[RB_STORE_F32] = "f32", [RB_STORE_U16] = "u16",
                                    [RB_STORE_U8] = "u8"};

static int parse_zfp(const char *text, rb_storage *s)
{
    rb_spec spec;
    if (rb_spec_split(text, "storage", &spec)) return RB_ERR_INPUT;
    if (spec.count != 1) {
        rb_error("storage '%s' needs exactly one ZFP mode (allowed: %s)", text, ALLOWED);
        return RB_ERR_INPUT;
    }
    for (size_t i = 0; i < RB_COUNT(zfp_modes); i++) {
        const char *value = rb_spec_take(&spec, zfp_modes[i].key);
        if (!value) continue;
        if (rb_parse_double(value, zfp_modes[i].key, text, &s->value)) return RB_ERR_INPUT;
        int whole = zfp_modes[i].kind == RB_STORE_ZFP_PRECISION;
        if (!(s->value > zfp_modes[i].lo && s->value <= zfp_modes[i].hi) ||
            (whole && s->value != floor(s->value))) {
            rb_error("%s=%s out of range in storage '%s' (allowed: %s)", zfp_modes[i].key, value,
                     text, ALLOWED);
            return RB_ERR_INPUT;
        }
        s->kind = zfp_modes[i].kind;
        return RB_OK;
    }
    rb_error("unknown ZFP mode '%s' in storage '%s' (allowed: %s)", spec.pairs[0].key, text,
             ALLOWED);
    return RB_ERR_INPUT;
}

int rb_storage_parse(const char *text, rb_storage *s)
{
    memset(s, 0, sizeof *s);
    for (int k = 0; k < (int)RB_COUNT(plain); k++)
        if (strcmp(text, plain[k]) == 0) return s->kind = k, RB_OK;
    if (strcmp(text, "zfp:reversible") == 0) return s->kind = RB_STORE_ZFP_REVERSIBLE, RB_OK;
    if (strncmp(text, "zfp:", 4) == 0) return parse_zfp(text, s);
    rb_error("unknown storage '%s' (allowed: %s)", text, ALLOWED);
    return RB_ERR_INPUT;
}

void rb_storage_format(const rb_storage *s, char *buf, size_t size)
{
    char value[32];
    if (s->kind <= RB_STORE_U8) {
        snprintf(buf, size, "%s", plain[s->kind]);
    } else if (s->kind == RB_STORE_ZFP_REVERSIBLE) {
        snprintf(buf, size, "zfp:reversible");
    } else {
        rb_format_double(value, sizeof value, s->value);
        snprintf(buf, size, "zfp:%s=%s", zfp_modes[s->kind - RB_STORE_ZFP_RATE].key, value);
    }
}

/* The samples rounded to 2^bits - 1 steps over their range [lo, hi], and back. */
static void quantise(float *s, size_t count, int bits)
{
    float lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < count; i++) lo = fminf(lo, s[i]), hi = fmaxf(hi, s[i]);
    double steps = ldexp(1, bits) - 1, step = hi > lo ? ((double)hi - lo) / steps : 0;
    for (size_t i = 0; i < count; i++) {
        double q = step > 0 ? round((s[i] - (double)lo) / step) : 0;
        s[i] = (float)(lo + q * step);
    }
}

/* Through libzfp: compress to a buffer of the stream's maximum size, decompress in place;
 * the stream's size into *bytes. */
static int through_zfp(const rb_storage *st, float *s, const int n[3], size_t *bytes)
{
    zfp_field *field = zfp_field_3d(s, zfp_type_float, (size_t)n[0], (size_t)n[1], (size_t)n[2]);
    zfp_stream *zfp = zfp_stream_open(NULL);
    void *buffer = NULL;
    bitstream *stream = NULL;
    int ok = field && zfp;
    if (ok) {
        if (st->kind == RB_STORE_ZFP_RATE)
            zfp_stream_set_rate(zfp, st->value, zfp_type_float, 3, zfp_false);
        else if (st->kind == RB_STORE_ZFP_ACCURACY)
            zfp_stream_set_accuracy(zfp, st->value);
        else if (st->kind == RB_STORE_ZFP_PRECISION)
            zfp_stream_set_precision(zfp, (unsigned)st->value);
        else
            zfp_stream_set_reversible(zfp);
        size_t most = zfp_stream_maximum_size(zfp, field);
        ok = (buffer = malloc(most)) && (stream = stream_open(buffer, most));
        if (ok) {
            zfp_stream_set_bit_stream(zfp, stream);
            zfp_stream_rewind(zfp);
            *bytes = zfp_compress(zfp, field);
            zfp_stream_rewind(zfp);
            ok = *bytes > 0 && zfp_decompress(zfp, field) == *bytes;
        }
    }
    if (stream) stream_close(stream);
    free(buffer);
    if (zfp) zfp_stream_close(zfp);
    if (field) zfp_field_free(field);
    if (!ok) rb_error("ZFP could not encode or decode %d x %d x %d samples", n[0], n[1], n[2]);
    return ok ? RB_OK : RB_ERR_RUNTIME;
}

int rb_storage_apply(const rb_storage *s, float *samples, const int n[3], int grids, double *bits)
{
    size_t grid = (size_t)n[0] * n[1] * n[2], count = grid * (size_t)grids, bytes = 0;
    switch (s->kind) {
    case RB_STORE_F32: *bits = 32; return RB_OK;
    case RB_STORE_U16: quantise(samples, count, 16); *bits = 16; return RB_OK;
    case RB_STORE_U8: quantise(samples, count, 8); *bits = 8; return RB_OK;
    default: /* a field a grid: ZFP's blocks of 4^3 never straddle two cosets */
        for (int g = 0; g < grids; g++) {
            size_t one = 0;
            int st = through_zfp(s, samples + g * grid, n, &one);
            if (st) return st;
            bytes += one;
        }
        *bits = 8.0 * (double)bytes / (double)count;
        return RB_OK;
    }
}
