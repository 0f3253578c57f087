#include "catalogue/spec.h"

#include "common.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int copy_piece(char *dst, size_t cap, const char *src, size_t len)
{
    if (len >= cap) return -1;
    memcpy(dst, src, len);
    dst[len] = '\0';
    return 0;
}

/* Appends ",piece" to the previous pair's value (a comma inside a value, as in n=64,64,32). */
static int continue_value(rb_spec *spec, const char *piece, size_t len)
{
    if (spec->count == 0) {
        rb_error("missing '=' in '%.*s' of %s spec '%s' (expected key=value)", (int)len, piece,
                 spec->what, spec->text);
        return RB_ERR_INPUT;
    }
    char *value = spec->pairs[spec->count - 1].value;
    size_t have = strlen(value);
    if (have + 1 + len >= RB_SPEC_VALUE_MAX) {
        rb_error("value too long in %s spec '%s'", spec->what, spec->text);
        return RB_ERR_INPUT;
    }
    value[have] = ',';
    memcpy(value + have + 1, piece, len);
    value[have + 1 + len] = '\0';
    return RB_OK;
}

static int add_pair(rb_spec *spec, const char *piece, size_t len)
{
    const char *eq = memchr(piece, '=', len);
    if (!eq) return continue_value(spec, piece, len);
    size_t klen = (size_t)(eq - piece), vlen = len - klen - 1;
    if (klen == 0) {
        rb_error("empty key in '%.*s' of %s spec '%s'", (int)len, piece, spec->what, spec->text);
        return RB_ERR_INPUT;
    }
    if (vlen == 0) {
        rb_error("missing value for '%.*s' in %s spec '%s'", (int)klen, piece, spec->what,
                 spec->text);
        return RB_ERR_INPUT;
    }
    if (spec->count == RB_SPEC_MAX_KEYS) {
        rb_error("too many keys in %s spec '%s'", spec->what, spec->text);
        return RB_ERR_INPUT;
    }
    rb_spec_pair *p = &spec->pairs[spec->count];
    if (copy_piece(p->key, sizeof p->key, piece, klen) ||
        copy_piece(p->value, sizeof p->value, eq + 1, vlen)) {
        rb_error("key or value too long in %s spec '%s'", spec->what, spec->text);
        return RB_ERR_INPUT;
    }
    for (int i = 0; i < spec->count; i++) {
        if (strcmp(spec->pairs[i].key, p->key) == 0) {
            rb_error("duplicated key '%s' in %s spec '%s'", p->key, spec->what, spec->text);
            return RB_ERR_INPUT;
        }
    }
    p->used = 0;
    spec->count++;
    return RB_OK;
}

int rb_spec_split(const char *text, const char *what, rb_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    spec->text = text;
    spec->what = what;
    const char *colon = strchr(text, ':');
    size_t nlen = colon ? (size_t)(colon - text) : strlen(text);
    if (nlen == 0) {
        rb_error("empty %s spec '%s' (see reconbench list)", what, text);
        return RB_ERR_INPUT;
    }
    if (copy_piece(spec->name, sizeof spec->name, text, nlen)) {
        rb_error("unknown %s '%.40s...'", what, text);
        return RB_ERR_INPUT;
    }
    if (!colon) return RB_OK;
    const char *piece = colon + 1;
    if (*piece == '\0') {
        rb_error("nothing after ':' in %s spec '%s'", what, text);
        return RB_ERR_INPUT;
    }
    for (;;) {
        const char *comma = strchr(piece, ',');
        size_t len = comma ? (size_t)(comma - piece) : strlen(piece);
        if (len == 0) {
            rb_error("empty field in %s spec '%s'", what, text);
            return RB_ERR_INPUT;
        }
        int st = add_pair(spec, piece, len);
        if (st) return st;
        if (!comma) return RB_OK;
        piece = comma + 1;
    }
}

const char *rb_spec_take(rb_spec *spec, const char *key)
{
    for (int i = 0; i < spec->count; i++) {
        if (strcmp(spec->pairs[i].key, key) == 0) {
            spec->pairs[i].used = 1;
            return spec->pairs[i].value;
        }
    }
    return NULL;
}

int rb_spec_check_used(const rb_spec *spec, const char *allowed)
{
    for (int i = 0; i < spec->count; i++) {
        if (!spec->pairs[i].used) {
            rb_error("unknown key '%s' in %s spec '%s' (%s takes: %s)", spec->pairs[i].key,
                     spec->what, spec->text, spec->name, allowed);
            return RB_ERR_INPUT;
        }
    }
    return RB_OK;
}

int rb_parse_double(const char *text, const char *key, const char *spec, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v) || errno == ERANGE) {
        rb_error("bad number '%s' for %s in '%s' (expected a finite decimal number)", text, key,
                 spec);
        return RB_ERR_INPUT;
    }
    *out = v + 0.0; /* -0 is 0, as the canonical spec prints it */
    return RB_OK;
}

int rb_parse_int(const char *text, const char *key, const char *spec, long lo, long hi,
                 long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        rb_error("bad value '%s' for %s in '%s' (expected an integer from %ld to %ld)", text, key,
                 spec, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}
