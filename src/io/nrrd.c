#include "io/nrrd.h"

#include "common.h"
#include "io/number.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#define HEADER_MAX (1 << 20)

static const struct {
    const char *name;
    int type;
} type_names[] = {
    {"uchar", RB_NRRD_U8},          {"unsigned char", RB_NRRD_U8},
    {"uint8", RB_NRRD_U8},          {"uint8_t", RB_NRRD_U8},
    {"short", RB_NRRD_I16},         {"short int", RB_NRRD_I16},
    {"signed short", RB_NRRD_I16},  {"signed short int", RB_NRRD_I16},
    {"int16", RB_NRRD_I16},         {"int16_t", RB_NRRD_I16},
    {"ushort", RB_NRRD_U16},        {"unsigned short", RB_NRRD_U16},
    {"unsigned short int", RB_NRRD_U16}, {"uint16", RB_NRRD_U16},
    {"uint16_t", RB_NRRD_U16},      {"float", RB_NRRD_F32},
    {"double", RB_NRRD_F64},
};
static const size_t type_bytes[] = {1, 2, 2, 4, 8};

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

/* One "key: value" line into its slot; comments and key/value pairs (key:=value) pass. */
static int take_line(fields *f, char *line)
{
    if (line[0] == '#' || !*trim(line)) return RB_OK;
    char *colon = strstr(line, ": ");
    if (strstr(line, ":=") && (!colon || strstr(line, ":=") < colon)) return RB_OK;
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

static int interpret_layout(const fields *f, int max_n, rb_nrrd *h)
{
    if (!f->type || !f->dimension || !f->sizes || !f->encoding) {
        rb_error("NRRD '%s': the header needs type, dimension, sizes and encoding", f->path);
        return RB_ERR_INPUT;
    }
    h->type = -1;
    for (size_t i = 0; i < RB_COUNT(type_names); i++)
        if (strcmp(f->type, type_names[i].name) == 0) h->type = type_names[i].type;
    if (h->type < 0)
        return refuse(f->path, "type", f->type, "uchar, short, ushort, float or double");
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
    if (strcmp(f->encoding, "raw") == 0) h->gzip = 0;
    else if (strcmp(f->encoding, "gzip") == 0 || strcmp(f->encoding, "gz") == 0) h->gzip = 1;
    else return refuse(f->path, "encoding", f->encoding, "raw or gzip");
    if (!f->endian) {
        if (type_bytes[h->type] > 1) {
            rb_error("NRRD '%s': type '%s' needs an endian field", f->path, f->type);
            return RB_ERR_INPUT;
        }
    } else if (strcmp(f->endian, "big") == 0) {
        h->big_endian = 1;
    } else if (strcmp(f->endian, "little") != 0) {
        return refuse(f->path, "endian", f->endian, "little or big");
    }
    if (f->line_skip && strcmp(f->line_skip, "0") != 0)
        return refuse(f->path, "line skip", f->line_skip, "0");
    return RB_OK;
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

static size_t data_bytes(const rb_nrrd *h)
{
    return (size_t)h->n[0] * h->n[1] * h->n[2] * type_bytes[h->type];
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
    if (!h->gzip && (have < 0 || (uint64_t)have != data_bytes(h))) {
        rb_error("NRRD '%s': the raw data has %ld bytes but sizes %d %d %d of %s need %zu",
                 f->path, have < 0 ? 0 : have, h->n[0], h->n[1], h->n[2], f->type,
                 data_bytes(h));
        return RB_ERR_INPUT;
    }
    /* deflate shrinks at most about 1032:1: a larger claim is a wrong header */
    if (h->gzip && (have <= 0 || data_bytes(h) / 1032 > (size_t)have)) {
        rb_error("NRRD '%s': %ld bytes of gzip data cannot hold the %zu the sizes need",
                 f->path, have < 0 ? 0 : have, data_bytes(h));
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

static int read_data(const rb_nrrd *h, unsigned char *raw, size_t need)
{
    FILE *fp = fopen(h->data_path, "rb");
    int st = RB_OK;
    if (!fp || fseek(fp, h->data_offset, SEEK_SET) != 0) {
        rb_error("cannot read NRRD data '%s'", h->data_path);
        if (fp) fclose(fp);
        return RB_ERR_RUNTIME;
    }
    if (!h->gzip) {
        if (fread(raw, 1, need, fp) != need) {
            rb_error("NRRD data '%s' ends early", h->data_path);
            st = RB_ERR_INPUT;
        }
        fclose(fp);
        return st;
    }
    long size = file_size(h->data_path) - h->data_offset;
    unsigned char *packed = size > 0 ? malloc((size_t)size) : NULL;
    if (!packed || fread(packed, 1, (size_t)size, fp) != (size_t)size) {
        rb_error("cannot read NRRD data '%s'", h->data_path);
        free(packed);
        fclose(fp);
        return RB_ERR_RUNTIME;
    }
    fclose(fp);
    z_stream z = {0};
    z.next_in = packed;
    z.avail_in = (uInt)size;
    z.next_out = raw;
    z.avail_out = (uInt)need;
    int zs = inflateInit2(&z, 15 + 32); /* gzip or zlib header */
    if (zs == Z_OK) zs = inflate(&z, Z_FINISH);
    if (zs != Z_STREAM_END || z.total_out != need) {
        rb_error("NRRD '%s': the gzip data %s (%lu of %zu bytes)", h->data_path,
                 zs == Z_STREAM_END || zs == Z_BUF_ERROR ? "has the wrong length" : "is corrupt",
                 (unsigned long)z.total_out, need);
        st = RB_ERR_INPUT;
    }
    inflateEnd(&z);
    free(packed);
    return st;
}

/* One sample's bytes, in the file's byte order, as a float. */
static float decode(const unsigned char *b, int type, int big)
{
    size_t n = type_bytes[type];
    uint64_t u = 0;
    for (size_t i = 0; i < n; i++) u |= (uint64_t)b[big ? i : n - 1 - i] << (8 * (n - 1 - i));
    switch (type) {
    case RB_NRRD_U8: return (float)u;
    case RB_NRRD_I16: return (float)(int16_t)(uint16_t)u;
    case RB_NRRD_U16: return (float)(uint16_t)u;
    case RB_NRRD_F32: {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, 4);
        return f;
    }
    default: {
        double d;
        memcpy(&d, &u, 8);
        return (float)d;
    }
    }
}

int rb_nrrd_read(const rb_nrrd *h, float *out)
{
    size_t need = data_bytes(h), bytes = type_bytes[h->type];
    unsigned char *raw = malloc(need);
    if (!raw) {
        rb_error("out of memory for NRRD data '%s' (%zu bytes)", h->data_path, need);
        return RB_ERR_RUNTIME;
    }
    int st = read_data(h, raw, need);
    for (size_t i = 0; !st && i < need / bytes; i++)
        out[i] = decode(raw + i * bytes, h->type, h->big_endian);
    free(raw);
    return st;
}
