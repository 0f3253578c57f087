#include "io/nrrd.h"

#include "common.h"
#include "catalogue/lattice.h"
#include "io/number.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <zlib.h>

#define HEADER_MAX (1 << 20)

/* How a type's bytes read: an unsigned or a two's complement integer, or IEEE 754. */
enum { UNSIGNED, SIGNED, REAL };

/* The types by RB_NRRD_*: the name messages give (Teem's short one), bytes, form, and an
 * integer's range (ascii numbers are checked against it). */
static const struct {
    const char *name;
    int bytes, form;
    long long lo;
    unsigned long long hi;
} types[] = {
    [RB_NRRD_I8] = {"signed char", 1, SIGNED, INT8_MIN, INT8_MAX},
    [RB_NRRD_U8] = {"uchar", 1, UNSIGNED, 0, UINT8_MAX},
    [RB_NRRD_I16] = {"short", 2, SIGNED, INT16_MIN, INT16_MAX},
    [RB_NRRD_U16] = {"ushort", 2, UNSIGNED, 0, UINT16_MAX},
    [RB_NRRD_I32] = {"int", 4, SIGNED, INT32_MIN, INT32_MAX},
    [RB_NRRD_U32] = {"uint", 4, UNSIGNED, 0, UINT32_MAX},
    [RB_NRRD_I64] = {"longlong", 8, SIGNED, INT64_MIN, INT64_MAX},
    [RB_NRRD_U64] = {"ulonglong", 8, UNSIGNED, 0, UINT64_MAX},
    [RB_NRRD_F32] = {"float", 4, REAL, 0, 0},
    [RB_NRRD_F64] = {"double", 8, REAL, 0, 0},
};

/* A name a header may give, and the RB_NRRD_* value it stands for. */
typedef struct {
    const char *name;
    int value;
} named;

/* Every name Teem reads for a type, case aside (_nrrdTypeStrEqv in Teem's enumsNrrd.c): not
 * plain "char", whose signedness C leaves open, and no "block". */
static const named type_names[] = {
    {"signed char", RB_NRRD_I8},         {"int8", RB_NRRD_I8},
    {"int8_t", RB_NRRD_I8},              {"uchar", RB_NRRD_U8},
    {"unsigned char", RB_NRRD_U8},       {"uint8", RB_NRRD_U8},
    {"uint8_t", RB_NRRD_U8},             {"short", RB_NRRD_I16},
    {"short int", RB_NRRD_I16},          {"signed short", RB_NRRD_I16},
    {"signed short int", RB_NRRD_I16},   {"int16", RB_NRRD_I16},
    {"int16_t", RB_NRRD_I16},            {"ushort", RB_NRRD_U16},
    {"unsigned short", RB_NRRD_U16},     {"unsigned short int", RB_NRRD_U16},
    {"uint16", RB_NRRD_U16},             {"uint16_t", RB_NRRD_U16},
    {"int", RB_NRRD_I32},                {"signed int", RB_NRRD_I32},
    {"int32", RB_NRRD_I32},              {"int32_t", RB_NRRD_I32},
    {"uint", RB_NRRD_U32},               {"unsigned int", RB_NRRD_U32},
    {"uint32", RB_NRRD_U32},             {"uint32_t", RB_NRRD_U32},
    {"longlong", RB_NRRD_I64},           {"long long", RB_NRRD_I64},
    {"long long int", RB_NRRD_I64},      {"signed long long", RB_NRRD_I64},
    {"signed long long int", RB_NRRD_I64}, {"int64", RB_NRRD_I64},
    {"int64_t", RB_NRRD_I64},            {"ulonglong", RB_NRRD_U64},
    {"unsigned long long", RB_NRRD_U64}, {"unsigned long long int", RB_NRRD_U64},
    {"uint64", RB_NRRD_U64},             {"uint64_t", RB_NRRD_U64},
    {"float", RB_NRRD_F32},              {"double", RB_NRRD_F64},
};

static size_t count_of(const rb_nrrd *h) { return (size_t)h->n[0] * h->n[1] * h->n[2]; }
static size_t data_bytes(const rb_nrrd *h) { return count_of(h) * types[h->type].bytes; }

/* The fewest bytes of stored data that can hold the samples. Raw: their bytes. gzip: deflate
 * shrinks at most about 1032:1, a larger claim is a wrong header. ascii: a digit each, a
 * separator between. */
static size_t least_raw(const rb_nrrd *h) { return data_bytes(h); }
static size_t least_gzip(const rb_nrrd *h)
{
    return data_bytes(h) > 1032 ? data_bytes(h) / 1032 : 1;
}
static size_t least_ascii(const rb_nrrd *h) { return 2 * count_of(h) - 1; }

static int read_raw(const rb_nrrd *h, char *stored, size_t size, float *out);
static int read_gzip(const rb_nrrd *h, char *stored, size_t size, float *out);
static int read_ascii(const rb_nrrd *h, char *stored, size_t size, float *out);

/* The encodings by RB_NRRD_*: the name messages give, whether the byte order matters, the
 * fewest bytes of stored data (and whether exactly those), and the reader of that data. */
static const struct {
    const char *name;
    int binary, exact;
    size_t (*least)(const rb_nrrd *h);
    int (*read)(const rb_nrrd *h, char *stored, size_t size, float *out); /* into floats */
} encodings[] = {
    [RB_NRRD_RAW] = {"raw", 1, 1, least_raw, read_raw},
    [RB_NRRD_GZIP] = {"gzip", 1, 0, least_gzip, read_gzip},
    [RB_NRRD_ASCII] = {"ascii", 0, 0, least_ascii, read_ascii},
};

/* Teem's names for them, case aside (_nrrdEncodingTypeStrEqv); not hex or bzip2. */
static const named encoding_names[] = {
    {"raw", RB_NRRD_RAW},     {"gzip", RB_NRRD_GZIP}, {"gz", RB_NRRD_GZIP},
    {"ascii", RB_NRRD_ASCII}, {"txt", RB_NRRD_ASCII}, {"text", RB_NRRD_ASCII},
};

/* Fields read but not needed: they describe, they do not change the samples or the lattice. */
static const char *const ignored[] = {
    "content", "kinds", "units", "labels", "thicknesses", "min", "max", "old min", "oldmin",
    "old max", "oldmax", "sample units", "sampleunits", "space", "space units", "spaceunits",
    "measurement frame", "measurementframe", "axis maxs", "axismaxs", "number", "block size",
    "blocksize",
};

/* The header's fields as written, before they are interpreted. */
typedef struct {
    const char *path;
    char *type, *dimension, *sizes, *encoding, *endian, *spacings, *directions, *origin, *mins,
        *centers, *data_file, *byte_skip, *line_skip, *space_dimension;
    char *lattice; /* the key/value pair lattice:= (issue 28) */
} fields;

static int refuse(const char *path, const char *field, const char *value, const char *allowed)
{
    rb_error("NRRD '%s': %s '%s' not supported (%s)", path, field, value, allowed);
    return RB_ERR_INPUT;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *end = s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1])) *--end = '\0';
    return s;
}

/* One "key: value" line into its slot; comments and key/value pairs (key:=value) pass, but for
 * lattice:=. */
static int take_line(fields *f, char *line)
{
    if (line[0] == '#' || !*trim(line)) return RB_OK;
    char *colon = strstr(line, ": "), *pair = strstr(line, ":=");
    if (pair && (!colon || pair < colon)) {
        *pair = '\0';
        if (strcmp(trim(line), "lattice") == 0) f->lattice = trim(pair + 2);
        return RB_OK;
    }
    if (!colon) {
        rb_error("NRRD '%s': header line '%.60s' is not 'field: value'", f->path, line);
        return RB_ERR_INPUT;
    }
    *colon = '\0';
    char *key = trim(line), *value = trim(colon + 2);
    for (char *c = key; *c; c++) *c = (char)tolower((unsigned char)*c);
    struct {
        const char *key;
        char **slot;
    } known[] = {{"type", &f->type},           {"dimension", &f->dimension},
                 {"sizes", &f->sizes},         {"encoding", &f->encoding},
                 {"endian", &f->endian},       {"spacings", &f->spacings},
                 {"space directions", &f->directions}, {"space origin", &f->origin},
                 {"axis mins", &f->mins},      {"axismins", &f->mins},
                 {"centers", &f->centers},     {"centerings", &f->centers},
                 {"data file", &f->data_file}, {"datafile", &f->data_file},
                 {"byte skip", &f->byte_skip}, {"byteskip", &f->byte_skip},
                 {"line skip", &f->line_skip}, {"lineskip", &f->line_skip},
                 {"space dimension", &f->space_dimension}};
    for (size_t i = 0; i < RB_COUNT(known); i++)
        if (strcmp(key, known[i].key) == 0) {
            *known[i].slot = value;
            return RB_OK;
        }
    for (size_t i = 0; i < RB_COUNT(ignored); i++)
        if (strcmp(key, ignored[i]) == 0) return RB_OK;
    rb_error("NRRD '%s': field '%s' not supported", f->path, key);
    return RB_ERR_INPUT;
}

/* Three numbers of a field, separated by blanks (or by commas inside vectors). */
static int three_numbers(const char *path, const char *field, const char *text, double *v)
{
    char *end;
    for (int a = 0; a < 3; a++) {
        errno = 0;
        v[a] = strtod(text, &end);
        if (end == text || errno || !isfinite(v[a])) {
            rb_error("NRRD '%s': %s '%s' needs three finite numbers", path, field, text);
            return RB_ERR_INPUT;
        }
        text = end;
        while (isspace((unsigned char)*text) || *text == ',') text++;
    }
    if (*text) {
        rb_error("NRRD '%s': %s '%s' has more than three numbers", path, field, text);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* "(x,y,z)" vectors, count of them, into v (the parentheses become blanks). */
static int vectors(const char *path, const char *field, const char *text, int count, double *v)
{
    char copy[1024];
    if (strlen(text) >= sizeof copy) return refuse(path, field, "(too long)", "three vectors");
    strcpy(copy, text);
    char *at = copy;
    for (int i = 0; i < count; i++) {
        char *open = strchr(at, '('), *close = open ? strchr(open, ')') : NULL;
        if (!open || !close) {
            rb_error("NRRD '%s': %s '%s' needs %d vectors (x,y,z)", path, field, text, count);
            return RB_ERR_INPUT;
        }
        *close = '\0';
        if (three_numbers(path, field, open + 1, v + 3 * i)) return RB_ERR_INPUT;
        at = close + 1;
    }
    if (*trim(at)) {
        rb_error("NRRD '%s': %s '%s' has more than %d vectors", path, field, text, count);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* "a, b, c or d" of the names in messages, from the tables. */
static void list_names(char *buf, size_t size, const char *(*name)(size_t i), size_t count)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < count && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s",
                                 i == 0 ? "" : i + 1 == count ? " or " : ", ", name(i));
}

static const char *type_name(size_t i) { return types[i].name; }
static const char *encoding_name(size_t i) { return encoding_names[i].name; }

/* The value of text's name in the table, case aside, or -1. */
static int lookup(const named *table, size_t count, const char *text)
{
    for (size_t i = 0; i < count; i++)
        if (strcasecmp(text, table[i].name) == 0) return table[i].value;
    return -1;
}

static int find_type_and_encoding(const fields *f, rb_nrrd *h)
{
    char names[192], allowed[256];
    if ((h->type = lookup(type_names, RB_COUNT(type_names), f->type)) < 0) {
        list_names(names, sizeof names, type_name, RB_COUNT(types));
        snprintf(allowed, sizeof allowed, "%s, or another of Teem's names for them", names);
        return refuse(f->path, "type", f->type, allowed);
    }
    if ((h->encoding = lookup(encoding_names, RB_COUNT(encoding_names), f->encoding)) < 0) {
        list_names(allowed, sizeof allowed, encoding_name, RB_COUNT(encoding_names));
        return refuse(f->path, "encoding", f->encoding, allowed);
    }
    return RB_OK;
}

/* lattice:= names the kind; the third axis must then hold a whole number of cosets. */
static int interpret_lattice(const fields *f, rb_nrrd *h)
{
    if (!f->lattice) return RB_OK;
    int kind = rb_lattice_find(f->lattice);
    if (kind < 0) return refuse(f->path, "lattice", f->lattice, "cc, bcc or fcc");
    int cosets = rb_lattice(kind)->cosets;
    if (h->n[2] % cosets != 0) {
        rb_error("NRRD '%s': sizes '%s': a %s volume's third size holds its %d cosets one after "
                 "another, so a multiple of %d", f->path, f->sizes, f->lattice, cosets, cosets);
        return RB_ERR_INPUT;
    }
    h->lattice_kind = kind;
    return RB_OK;
}

static int interpret_layout(const fields *f, int max_n, rb_nrrd *h)
{
    if (!f->type || !f->dimension || !f->sizes || !f->encoding) {
        rb_error("NRRD '%s': the header needs type, dimension, sizes and encoding", f->path);
        return RB_ERR_INPUT;
    }
    if (find_type_and_encoding(f, h)) return RB_ERR_INPUT;
    if (strcmp(f->dimension, "3") != 0) return refuse(f->path, "dimension", f->dimension, "3");
    if (f->space_dimension && strcmp(f->space_dimension, "3") != 0)
        return refuse(f->path, "space dimension", f->space_dimension, "3");
    double n[3];
    if (three_numbers(f->path, "sizes", f->sizes, n)) return RB_ERR_INPUT;
    for (int a = 0; a < 3; a++) {
        if (n[a] != floor(n[a]) || n[a] < 1 || n[a] > max_n) {
            rb_error("NRRD '%s': sizes '%s': each a whole number from 1 to %d", f->path, f->sizes,
                     max_n);
            return RB_ERR_INPUT;
        }
        h->n[a] = (int)n[a];
    }
    int binary = encodings[h->encoding].binary; /* ascii numbers have no byte order */
    if (binary && !f->endian && types[h->type].bytes > 1) {
        rb_error("NRRD '%s': type '%s' needs an endian field", f->path, f->type);
        return RB_ERR_INPUT;
    }
    if (binary && f->endian && strcmp(f->endian, "little") != 0) {
        if (strcmp(f->endian, "big") != 0)
            return refuse(f->path, "endian", f->endian, "little or big");
        h->big_endian = 1;
    }
    if (f->line_skip && strcmp(f->line_skip, "0") != 0)
        return refuse(f->path, "line skip", f->line_skip, "0");
    return interpret_lattice(f, h);
}

/* Spacings (or axis-aligned space directions), then the first sample's place: the space
 * origin, or the axis mins (a cell-centred axis's first sample half a spacing inside). */
static int interpret_geometry(const fields *f, rb_nrrd *h)
{
    for (int a = 0; a < 3; a++) h->spacing[a] = 1, h->origin[a] = 0;
    if (f->spacings && f->directions)
        return refuse(f->path, "spacings", f->spacings, "spacings or space directions, not both");
    if (f->spacings && three_numbers(f->path, "spacings", f->spacings, h->spacing))
        return RB_ERR_INPUT;
    if (f->directions) {
        double d[9];
        if (vectors(f->path, "space directions", f->directions, 3, d)) return RB_ERR_INPUT;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                if (a != b && d[3 * a + b] != 0)
                    return refuse(f->path, "space directions", f->directions,
                                  "axis-aligned: the lattice is parallel to the world axes");
        for (int a = 0; a < 3; a++) h->spacing[a] = d[4 * a];
    }
    for (int a = 0; a < 3; a++)
        if (!(h->spacing[a] > 0))
            return refuse(f->path, f->spacings ? "spacings" : "space directions",
                          f->spacings ? f->spacings : f->directions, "positive spacings");
    int cell[3] = {0, 0, 0};
    if (f->centers) {
        char copy[256], *save = NULL, *word;
        snprintf(copy, sizeof copy, "%s", f->centers);
        word = strtok_r(copy, " \t", &save);
        for (int a = 0; a < 3; a++, word = strtok_r(NULL, " \t", &save)) {
            if (!word || (strcmp(word, "cell") && strcmp(word, "node") && strcmp(word, "???") &&
                          strcmp(word, "none")))
                return refuse(f->path, "centers", f->centers, "three of cell, node, ???");
            cell[a] = strcmp(word, "cell") == 0;
        }
    }
    if (f->origin) return vectors(f->path, "space origin", f->origin, 1, h->origin);
    if (f->mins) {
        if (three_numbers(f->path, "axis mins", f->mins, h->origin)) return RB_ERR_INPUT;
        for (int a = 0; a < 3; a++) h->origin[a] += cell[a] ? h->spacing[a] / 2 : 0;
    }
    return RB_OK;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) ? (long)st.st_size : -1;
}

/* Where the data lies: after the blank line, or in the detached file (relative to the
 * header's folder), from the byte skip on; raw data must have exactly the samples' bytes. */
static int locate_data(const fields *f, long header_end, rb_nrrd *h)
{
    long skip = 0;
    if (f->byte_skip) {
        char *end;
        errno = 0;
        skip = strtol(f->byte_skip, &end, 10);
        if (end == f->byte_skip || *end || errno || skip < 0)
            return refuse(f->path, "byte skip", f->byte_skip, "a whole number of bytes, >= 0");
    }
    if (f->data_file) {
        if (strcmp(f->data_file, "LIST") == 0 || strchr(f->data_file, '%') ||
            strchr(f->data_file, ' '))
            return refuse(f->path, "data file", f->data_file, "one file name");
        const char *slash = strrchr(f->path, '/');
        int folder = f->data_file[0] == '/' || !slash ? 0 : (int)(slash - f->path + 1);
        if ((size_t)folder + strlen(f->data_file) >= sizeof h->data_path)
            return refuse(f->path, "data file", f->data_file, "a shorter path");
        snprintf(h->data_path, sizeof h->data_path, "%.*s%s", folder, f->path, f->data_file);
        h->data_offset = skip;
    } else {
        if (header_end < 0) {
            rb_error("NRRD '%s': no blank line ends the header and no data file is named",
                     f->path);
            return RB_ERR_INPUT;
        }
        snprintf(h->data_path, sizeof h->data_path, "%s", f->path);
        h->data_offset = header_end + skip;
    }
    long size = file_size(h->data_path);
    if (size < 0) {
        rb_error("NRRD '%s': data file '%s' not found or not a regular file", f->path,
                 h->data_path);
        return RB_ERR_INPUT;
    }
    long have = size - h->data_offset;
    size_t least = encodings[h->encoding].least(h);
    if (have < 0) have = 0;
    if (encodings[h->encoding].exact && (size_t)have != least) {
        rb_error("NRRD '%s': the %s data has %ld bytes but sizes %d %d %d of %s need %zu",
                 f->path, encodings[h->encoding].name, have, h->n[0], h->n[1], h->n[2], f->type,
                 least);
        return RB_ERR_INPUT;
    }
    if ((size_t)have < least) {
        rb_error("NRRD '%s': %ld bytes of %s data cannot hold the %zu samples sizes %d %d %d "
                 "need", f->path, have, encodings[h->encoding].name, count_of(h), h->n[0],
                 h->n[1], h->n[2]);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int rb_nrrd_open(const char *path, int max_n, rb_nrrd *h)
{
    memset(h, 0, sizeof *h);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        rb_error("NRRD file '%s' cannot be opened: %s", path, strerror(errno));
        return RB_ERR_INPUT;
    }
    char *text = malloc(HEADER_MAX + 1);
    size_t got = text ? fread(text, 1, HEADER_MAX, fp) : 0;
    fclose(fp);
    if (!text) {
        rb_error("out of memory reading NRRD '%s'", path);
        return RB_ERR_RUNTIME;
    }
    text[got] = '\0';
    int st = RB_OK;
    fields f = {.path = path};
    long header_end = -1;
    if (got < 9 || strncmp(text, "NRRD000", 7) != 0 || text[7] < '1' || text[7] > '5' ||
        (text[8] != '\n' && text[8] != '\r')) {
        rb_error("'%s' is not an NRRD file (its first line must be NRRD0001 to NRRD0005)", path);
        st = RB_ERR_INPUT;
        goto done;
    }
    char *line = text;
    while (line < text + got) {
        char *nl = memchr(line, '\n', (size_t)(text + got - line));
        if (!nl) nl = text + got; /* a detached header's last line */
        *nl = '\0';
        if (nl > line && nl[-1] == '\r') nl[-1] = '\0';
        if (line != text && !*line) { /* the blank line: the data follows */
            header_end = (long)(nl + 1 - text);
            break;
        }
        if (line != text && (st = take_line(&f, line))) goto done;
        line = nl + 1;
    }
    if (header_end < 0 && got == HEADER_MAX) {
        rb_error("NRRD '%s': header longer than %d bytes", path, HEADER_MAX);
        st = RB_ERR_INPUT;
        goto done;
    }
    if (!(st = interpret_layout(&f, max_n, h)) && !(st = interpret_geometry(&f, h)))
        st = locate_data(&f, header_end, h);
done:
    free(text);
    return st;
}

/* The stored data, from the data offset to the end of its file, into *stored (*size bytes, a
 * NUL after them). */
static int read_stored(const rb_nrrd *h, char **stored, size_t *size)
{
    long have = file_size(h->data_path) - h->data_offset;
    FILE *fp = have >= 0 ? fopen(h->data_path, "rb") : NULL;
    *stored = fp ? malloc((size_t)have + 1) : NULL;
    int ok = *stored && fseek(fp, h->data_offset, SEEK_SET) == 0 &&
             fread(*stored, 1, (size_t)have, fp) == (size_t)have;
    if (fp) fclose(fp);
    if (!ok) {
        rb_error("cannot read NRRD data '%s'", h->data_path);
        free(*stored);
        return RB_ERR_RUNTIME;
    }
    (*stored)[have] = '\0';
    *size = (size_t)have;
    return RB_OK;
}

/* One sample's bytes, in the file's byte order, as a float. */
static float decode(const unsigned char *b, int type, int big)
{
    int n = types[type].bytes;
    uint64_t u = 0;
    for (int i = 0; i < n; i++) u |= (uint64_t)b[big ? i : n - 1 - i] << (8 * (n - 1 - i));
    if (types[type].form == REAL && n == 4) {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, 4);
        return f;
    }
    if (types[type].form == REAL) {
        double d;
        memcpy(&d, &u, 8);
        return (float)d; /* beyond float's range: an infinity, which the volume refuses */
    }
    int negative = types[type].form == SIGNED && u >> (8 * n - 1);
    if (!negative) return (float)u;
    uint64_t magnitude = (~u & (UINT64_MAX >> (64 - 8 * n))) + 1; /* two's complement */
    return -(float)magnitude;
}

static void decode_all(const rb_nrrd *h, const unsigned char *bytes, float *out)
{
    size_t n = (size_t)types[h->type].bytes;
    for (size_t i = 0; i < count_of(h); i++) out[i] = decode(bytes + i * n, h->type, h->big_endian);
}

static int read_raw(const rb_nrrd *h, char *stored, size_t size, float *out)
{
    if (size != data_bytes(h)) {
        rb_error("NRRD data '%s' changed since it was opened (%zu bytes, not %zu)", h->data_path,
                 size, data_bytes(h));
        return RB_ERR_INPUT;
    }
    decode_all(h, (unsigned char *)stored, out);
    return RB_OK;
}

static int read_gzip(const rb_nrrd *h, char *stored, size_t size, float *out)
{
    size_t need = data_bytes(h);
    unsigned char *raw = malloc(need);
    if (!raw) {
        rb_error("out of memory for NRRD data '%s' (%zu bytes)", h->data_path, need);
        return RB_ERR_RUNTIME;
    }
    z_stream z = {0};
    z.next_in = (unsigned char *)stored;
    z.avail_in = (uInt)size;
    z.next_out = raw;
    z.avail_out = (uInt)need;
    int zs = inflateInit2(&z, 15 + 32), st = RB_OK; /* gzip or zlib header */
    if (zs == Z_OK) zs = inflate(&z, Z_FINISH);
    if (zs != Z_STREAM_END || z.total_out != need) {
        rb_error("NRRD '%s': the gzip data %s (%lu of %zu bytes)", h->data_path,
                 zs == Z_STREAM_END || zs == Z_BUF_ERROR ? "has the wrong length" : "is corrupt",
                 (unsigned long)z.total_out, need);
        st = RB_ERR_INPUT;
    }
    inflateEnd(&z);
    if (!st) decode_all(h, raw, out);
    free(raw);
    return st;
}

/* What separates ascii numbers: white space, and commas (Teem skips a lone comma and those
 * before a number). */
static const char separators[] = " \t\r\n\v\f,";

/* One ascii number of the type: a whole number in an integer's range, any decimal for the
 * floats (nan and inf too: the volume's check refuses them with their place). */
static int ascii_number(const char *text, int type, float *out)
{
    char *end;
    errno = 0;
    if (types[type].form == REAL) {
        *out = types[type].bytes == 4 ? strtof(text, &end) : (float)strtod(text, &end);
        return end == text || *end;
    }
    if (types[type].form == UNSIGNED) {
        unsigned long long u = strchr(text, '-') ? 0 : strtoull(text, &end, 10);
        *out = (float)u;
        return strchr(text, '-') || end == text || *end || errno || u > types[type].hi;
    }
    long long v = strtoll(text, &end, 10);
    *out = (float)v;
    return end == text || *end || errno || v < types[type].lo || v > (long long)types[type].hi;
}

static int ascii_refusal(const rb_nrrd *h, size_t i, const char *text)
{
    char allowed[128];
    if (types[h->type].form == REAL) snprintf(allowed, sizeof allowed, "a decimal number");
    else snprintf(allowed, sizeof allowed, "a whole number from %lld to %llu", types[h->type].lo,
                  types[h->type].hi);
    rb_error("NRRD '%s': ascii number %zu of %zu is '%.40s' (allowed for type %s: %s)",
             h->data_path, i + 1, count_of(h), text, types[h->type].name, allowed);
    return RB_ERR_INPUT;
}

/* Exactly the samples' numbers, separated (separators[]); anything short, more or not a
 * number of the type is refused naming what was read. */
static int read_ascii(const rb_nrrd *h, char *stored, size_t size, float *out)
{
    size_t count = count_of(h);
    char *at = stored;
    if (strlen(stored) != size) {
        rb_error("NRRD '%s': the ascii data holds a zero byte (at byte %zu): not text",
                 h->data_path, strlen(stored));
        return RB_ERR_INPUT;
    }
    for (size_t i = 0; i < count; i++) {
        at += strspn(at, separators);
        if (!*at) {
            rb_error("NRRD '%s': the ascii data ends after %zu of the %zu numbers sizes %d %d %d "
                     "need", h->data_path, i, count, h->n[0], h->n[1], h->n[2]);
            return RB_ERR_INPUT;
        }
        char *end = at + strcspn(at, separators), was = *end;
        *end = '\0';
        if (ascii_number(at, h->type, &out[i])) return ascii_refusal(h, i, at);
        *end = was;
        at = end;
    }
    at += strspn(at, separators);
    if (*at) {
        rb_error("NRRD '%s': the ascii data has more than the %zu numbers sizes %d %d %d need "
                 "(the next is '%.*s')", h->data_path, count, h->n[0], h->n[1], h->n[2],
                 (int)(strcspn(at, separators) < 40 ? strcspn(at, separators) : 40), at);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int rb_nrrd_read(const rb_nrrd *h, float *out)
{
    char *stored;
    size_t size;
    int st = read_stored(h, &stored, &size);
    if (st) return st;
    st = encodings[h->encoding].read(h, stored, size, out);
    free(stored);
    return st;
}
