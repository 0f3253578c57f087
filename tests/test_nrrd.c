/* NRRD volumes in (issues 18, 26): every type by each of Teem's names for it, both byte orders,
 * raw, gzip and ascii, attached and detached data, the geometry fields, and the refusals, each
 * naming its field. The files are written here byte by byte from the format's definition
 * (teem.sourceforge.net/nrrd/format.html) and Teem's names (its enumsNrrd.c). */
#include "testutil.h"

#include "common.h"
#include "catalogue/lattice.h"
#include "catalogue/volume.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#define NX 5
#define NY 4
#define NZ 3
#define COUNT (NX * NY * NZ)

/* Teem's ten types, in its order, by their short names: bytes, and 'u'nsigned, 's'igned or
 * 'f'loating point. */
enum { T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_I64, T_U64, T_F32, T_F64, T_COUNT };
static const struct {
    const char *name;
    int size;
    char form;
} types[T_COUNT] = {
    {"signed char", 1, 's'}, {"uchar", 1, 'u'}, {"short", 2, 's'},    {"ushort", 2, 'u'},
    {"int", 4, 's'},         {"uint", 4, 'u'},  {"longlong", 8, 's'}, {"ulonglong", 8, 'u'},
    {"float", 4, 'f'},       {"double", 8, 'f'},
};

/* Sample i of each type, all exact in float (at most 24 significant bits): fractions for the
 * floats; for the integers small values at even i (the low bytes), large ones at odd i (the
 * high bytes: multiples of 2^(8 size - 6), below the type's maximum), the most negative value
 * of a signed type at i = 1. */
static double value(int type, int i)
{
    int bits = 8 * types[type].size, sign = types[type].form == 's';
    if (types[type].form == 'f') return i * 0.25 - 3.5;
    if (bits <= 16) return (i * 1237) % (1 << bits) - (sign ? 1 << (bits - 1) : 0);
    if (sign && i == 1) return -ldexp(1, bits - 1);
    if (i % 2 == 0) return i * 123457.0 - (sign ? 3000000 : 0);
    return ldexp(sign ? i - 30 : i, bits - 6);
}

/* The samples' bytes in the byte order asked for. */
static size_t encode(int type, int big, unsigned char *out)
{
    int n = types[type].size;
    for (int i = 0; i < COUNT; i++) {
        double v = value(type, i);
        uint64_t u;
        if (type == T_F32) {
            float f = (float)v;
            uint32_t w;
            memcpy(&w, &f, 4);
            u = w;
        } else if (type == T_F64) {
            memcpy(&u, &v, 8);
        } else {
            u = v < 0 ? (uint64_t)(int64_t)v : (uint64_t)v; /* two's complement, n bytes of it */
        }
        for (int b = 0; b < n; b++)
            out[i * n + b] = (unsigned char)(u >> (8 * (big ? n - 1 - b : b)));
    }
    return (size_t)COUNT * n;
}
/* gzip (not zlib) framing, as NRRD's gzip encoding is. */
static size_t gzip(const unsigned char *in, size_t n, unsigned char *out, size_t room)
{
    z_stream z = {0};
    assert_int_equal(deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    z.next_in = (unsigned char *)in;
    z.avail_in = (uInt)n;
    z.next_out = out;
    z.avail_out = (uInt)room;
    assert_int_equal(deflate(&z, Z_FINISH), Z_STREAM_END);
    size_t got = z.total_out;
    deflateEnd(&z);
    return got;
}

static char *temp_path(void)
{
    static char path[64];
    strcpy(path, "/tmp/rb_test_nrrdXXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    return path;
}

static void write_file(const char *path, const char *header, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(header, fp);
    if (n) assert_int_equal(fwrite(data, 1, n, fp), n);
    fclose(fp);
}

static void load(const char *path, rb_volume *v)
{
    char spec[128];
    snprintf(spec, sizeof spec, "nrrd:path=%s", path);
    assert_int_equal(rb_volume_parse(spec, v), RB_OK);
    assert_int_equal(rb_volume_load(v), RB_OK);
}

/* Writes a header of the fields (type, encoding, endian) and the body, loads it, and checks
 * every sample against value(type, i). */
static void check_loads(int type, const char *fields, const void *body, size_t n, const char *what)
{
    static int files;
    char *path = temp_path(), header[512];
    snprintf(header, sizeof header,
             "NRRD000%d\n# a comment\ndimension: 3\nsizes: %d %d %d\n%scontent: test:=ignored\n\n",
             1 + files++ % 5, NX, NY, NZ, fields);
    write_file(path, header, body, n);
    rb_volume v;
    load(path, &v);
    assert_true(v.n[0] == NX && v.n[1] == NY && v.n[2] == NZ);
    for (int i = 0; i < COUNT; i++)
        if (v.samples[i] != (float)value(type, i))
            fail_msg("%s: sample %d is %.9g, want %.9g", what, i, v.samples[i], value(type, i));
    assert_false(rb_volume_has_truth(&v));
    rb_volume_free(&v);
    unlink(path);
}

static void test_every_type_byte_order_and_encoding(void **state)
{
    (void)state;
    unsigned char data[COUNT * 8], packed[COUNT * 8 + 256];
    for (int type = 0; type < T_COUNT; type++)
        for (int big = 0; big < 2; big++)
            for (int gz = 0; gz < 2; gz++) {
                char fields[256];
                size_t n = encode(type, big, data);
                const void *body = data;
                if (gz) n = gzip(data, n, packed, sizeof packed), body = packed;
                snprintf(fields, sizeof fields, "type: %s\nendian: %s\nencoding: %s\n",
                         types[type].name, big ? "big" : "little", gz ? "gzip" : "raw");
                check_loads(type, fields, body, n, fields);
            }
}

/* Every name Teem's reader takes for a type (_nrrdTypeStrEqv in its enumsNrrd.c), case aside. */
static void test_every_teem_type_name(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        int type;
    } names[] = {
        {"signed char", T_I8}, {"int8", T_I8}, {"int8_t", T_I8},
        {"uchar", T_U8}, {"unsigned char", T_U8}, {"uint8", T_U8}, {"uint8_t", T_U8},
        {"short", T_I16}, {"short int", T_I16}, {"signed short", T_I16},
        {"signed short int", T_I16}, {"int16", T_I16}, {"int16_t", T_I16},
        {"ushort", T_U16}, {"unsigned short", T_U16}, {"unsigned short int", T_U16},
        {"uint16", T_U16}, {"uint16_t", T_U16},
        {"int", T_I32}, {"signed int", T_I32}, {"int32", T_I32}, {"int32_t", T_I32},
        {"uint", T_U32}, {"unsigned int", T_U32}, {"uint32", T_U32}, {"uint32_t", T_U32},
        {"longlong", T_I64}, {"long long", T_I64}, {"long long int", T_I64},
        {"signed long long", T_I64}, {"signed long long int", T_I64}, {"int64", T_I64},
        {"int64_t", T_I64},
        {"ulonglong", T_U64}, {"unsigned long long", T_U64}, {"unsigned long long int", T_U64},
        {"uint64", T_U64}, {"uint64_t", T_U64},
        {"float", T_F32}, {"double", T_F64},
        {"UChar", T_U8}, {"Unsigned Long Long", T_U64}, {"FLOAT", T_F32},
    };
    unsigned char data[COUNT * 8];
    for (size_t i = 0; i < RB_COUNT(names); i++) {
        char fields[256];
        size_t n = encode(names[i].type, 0, data);
        snprintf(fields, sizeof fields, "type: %s\nendian: little\nencoding: raw\n", names[i].name);
        check_loads(names[i].type, fields, data, n, fields);
    }
}

/* Sample i of the type as ascii text: integers in full, the floats to 17 digits. */
static void format_value(int type, int i, char *buf, size_t size)
{
    snprintf(buf, size, types[type].form == 'f' ? "%.17g" : "%.0f", value(type, i));
}

/* Every type as ascii (by its three names, no endian field), the numbers parted by blanks,
 * line ends, tabs and commas as Teem's reader parts them (a lone comma, or one before or after a
 * number). */
static void test_ascii_every_type(void **state)
{
    (void)state;
    static const char *const names[] = {"ascii", "txt", "TEXT"};
    static const char *const separators[] = {" ", "\n", ", ", " , ", "\t", ",\n", ","};
    for (int type = 0; type < T_COUNT; type++) {
        char text[COUNT * 32] = "", fields[128], number[32];
        for (int i = 0; i < COUNT; i++) {
            format_value(type, i, number, sizeof number);
            strcat(text, i ? separators[i % RB_COUNT(separators)] : "");
            strcat(text, number);
        }
        strcat(text, "\n");
        snprintf(fields, sizeof fields, "type: %s\nencoding: %s\n", types[type].name,
                 names[type % RB_COUNT(names)]);
        check_loads(type, fields, text, strlen(text), fields);
    }
}

/* ascii data that is short, long, not numbers or out of the type's range is refused at load,
 * the message naming what was read. The body: count tens (two digits each, so that even 59
 * of them pass the header's length check), number `at` (from 1) replaced by `word`. */
static void test_ascii_refusals_name_what_was_read(void **state)
{
    (void)state;
    struct {
        const char *type;
        int count, at;
        const char *word, *named;
    } cases[] = {
        {"uchar", COUNT - 1, 0, "", "ends after 59 of the 60 numbers"},
        {"uchar", COUNT + 1, COUNT + 1, "7",
         "more than the 60 numbers sizes 5 4 3 need (the next is '7')"},
        {"float", COUNT, 5, "abc", "ascii number 5 of 60 is 'abc'"},
        {"float", COUNT, 5, "1.5e", "ascii number 5 of 60 is '1.5e'"},
        {"short", COUNT, 1, "2.5",
         "number 1 of 60 is '2.5' (allowed for type short: a whole number from -32768 to 32767)"},
        {"uchar", COUNT, 60, "256", "number 60 of 60 is '256'"},
        {"signed char", COUNT, 2, "-129", "number 2 of 60 is '-129'"},
        {"uint", COUNT, 3, "-1", "number 3 of 60 is '-1'"},
        {"int", COUNT, 4, "2147483648", "number 4 of 60 is '2147483648'"},
        {"ulonglong", COUNT, 4, "18446744073709551616", "is '18446744073709551616'"},
        {"longlong", COUNT, 4, "0x10", "is '0x10'"},
        {"double", COUNT, 8, "nan", "sample (2, 1, 0) is nan (1 of 60 samples"},
        {"float", COUNT, 8, "1e39", "sample (2, 1, 0) is inf (1 of 60 samples"},
    };
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        char text[COUNT * 32] = "", header[256], spec[128], *path = temp_path();
        for (int i = 1; i <= cases[c].count; i++) {
            strcat(text, i > 1 ? " " : "");
            strcat(text, i == cases[c].at ? cases[c].word : "10");
        }
        snprintf(header, sizeof header,
                 "NRRD0004\ntype: %s\ndimension: 3\nsizes: 5 4 3\nencoding: ascii\n\n%s\n",
                 cases[c].type, text);
        write_file(path, header, NULL, 0);
        snprintf(spec, sizeof spec, "nrrd:path=%s", path);
        rb_volume v;
        assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
        if (rb_volume_load(&v) != RB_ERR_INPUT) fail_msg("case %zu: accepted", c);
        if (!strstr(rb_last_error(), cases[c].named))
            fail_msg("case %zu: '%s' does not name '%s'", c, rb_last_error(), cases[c].named);
        rb_volume_free(&v);
        unlink(path);
    }
}

/* spacings with axis mins (cell-centred: the first sample half a spacing in), and axis-
 * aligned space directions with a space origin (the first sample's centre). */
static void test_geometry(void **state)
{
    (void)state;
    unsigned char data[COUNT];
    encode(T_U8, 0, data);
    struct {
        const char *fields;
        double origin[3], spacing[3];
    } cases[] = {
        {"spacings: 0.5 2 0.25\naxis mins: -1 0 3\ncenters: cell node node\n",
         {-0.75, 0, 3}, {0.5, 2, 0.25}},
        {"space: left-posterior-superior\nspace directions: (0.5,0,0) (0,2,0) (0,0,0.25)\n"
         "space origin: (-1,0,3)\n",
         {-1, 0, 3}, {0.5, 2, 0.25}},
        {"", {0, 0, 0}, {1, 1, 1}},
    };
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        char *path = temp_path(), header[512];
        snprintf(header, sizeof header,
                 "NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\n%sencoding: raw\n\n", NX,
                 NY, NZ, cases[c].fields);
        write_file(path, header, data, sizeof data);
        rb_volume v;
        load(path, &v);
        for (int a = 0; a < 3; a++) {
            tu_assert_close(v.origin[a], cases[c].origin[a], 0, 1, cases[c].fields);
            tu_assert_close(v.spacing[a], cases[c].spacing[a], 0, 1, cases[c].fields);
        }
        rb_volume_free(&v);
        unlink(path);
    }
}

/* A BCC volume (lattice:=bcc): its two cosets one after another along the third axis (sizes
 * 5 4 6: cosets of 5 4 3), the geometry the first coset's, the second shifted by half a spacing
 * on every axis; the samples in file order. */
static void test_bcc_lattice_key(void **state)
{
    (void)state;
    unsigned char data[2 * COUNT];
    for (int i = 0; i < 2 * COUNT; i++) data[i] = (unsigned char)(i * 7 % 251);
    char *path = temp_path();
    write_file(path,
               "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 5 4 6\nspacings: 0.5 0.5 0.5\n"
               "axis mins: 0 0 0\ncenters: node node node\nlattice:=bcc\nencoding: raw\n\n",
               data, sizeof data);
    rb_volume v;
    load(path, &v);
    assert_int_equal(v.lattice_kind, RB_LATTICE_BCC);
    assert_int_equal(v.n[0], NX);
    assert_int_equal(v.n[1], NY);
    assert_int_equal(v.n[2], NZ);
    assert_int_equal(rb_volume_count(&v), 2 * COUNT);
    double x[3];
    size_t s = COUNT + (2 * NY + 1) * NX + 3; /* the second coset's (3, 1, 2) */
    rb_volume_point(&v, s, x);
    const double want[3] = {1.75, 0.75, 1.25};
    for (int a = 0; a < 3; a++) tu_assert_close(x[a], want[a], 0, 1, "second coset");
    for (int i = 0; i < 2 * COUNT; i++) assert_true(v.samples[i] == data[i]);
    rb_volume_free(&v);
    unlink(path);
}

/* A detached header (.nhdr) naming its data file beside it, with a byte skip. */
static void test_detached_data_file(void **state)
{
    (void)state;
    unsigned char data[8 + COUNT * 2];
    memset(data, 0xee, 8);
    encode(T_U16, 1, data + 8);
    char *dpath = temp_path(), dname[64];
    write_file(dpath, "", data, sizeof data);
    const char *slash = strrchr(dpath, '/');
    snprintf(dname, sizeof dname, "%s", slash + 1);
    char *hpath = temp_path(), header[512];
    snprintf(header, sizeof header,
             "NRRD0005\ntype: unsigned short\ndimension: 3\nsizes: %d %d %d\nendian: big\n"
             "encoding: raw\nbyte skip: 8\ndata file: %s\n",
             NX, NY, NZ, dname);
    write_file(hpath, header, NULL, 0);
    rb_volume v;
    load(hpath, &v);
    for (int i = 0; i < COUNT; i++) assert_true(v.samples[i] == (float)value(T_U16, i));
    rb_volume_free(&v);
    unlink(hpath);
    unlink(dpath);
}

/* Each refused header says which field (or what) is wrong. */
static void test_refusals_name_the_field(void **state)
{
    (void)state;
    const char *good = "type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n";
    struct {
        const char *header; /* after the magic line; NULL: the good fields */
        const char *magic, *named;
        size_t data;
    } cases[] = {
        {NULL, "NRRD0006", "NRRD0001 to NRRD0005", COUNT},
        {NULL, "P5", "not an NRRD file", COUNT},
        {"type: block\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nblock size: 1\n", "NRRD0004",
         "type 'block' not supported (signed char, uchar, short, ushort, int, uint, longlong, "
         "ulonglong, float or double, or another of Teem's names for them)", COUNT},
        {"type: char\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n", "NRRD0004", "type 'char'",
         COUNT},
        {"type: uchar\ndimension: 2\nsizes: 5 4\nencoding: raw\n", "NRRD0004", "dimension '2'",
         20},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: hex\n", "NRRD0004",
         "encoding 'hex' not supported (raw, gzip, gz, ascii, txt or text)", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: ascii\n", "NRRD0004",
         "118 bytes of ascii data cannot hold the 60 samples", 2 * COUNT - 2},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: bzip2\n", "NRRD0004",
         "encoding 'bzip2'", COUNT},
        {"type: short\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n", "NRRD0004", "endian",
         COUNT * 2},
        {"type: uchar\ndimension: 3\nsizes: 5 4 0\nencoding: raw\n", "NRRD0004", "sizes", 0},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n"
         "space directions: (1,0.5,0) (0,1,0) (0,0,1)\n",
         "NRRD0004", "space directions", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nspacings: 1 -1 1\n",
         "NRRD0004", "spacings", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nfrobnicate: 1\n", "NRRD0004",
         "field 'frobnicate'", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nline skip: 2\n", "NRRD0004",
         "line skip", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\ndata file: LIST\n",
         "NRRD0004", "data file", 0},
        {NULL, "NRRD0004", "the raw data has 59 bytes", COUNT - 1},
        {"type: uchar\ndimension: 3\nencoding: raw\n", "NRRD0004", "needs type, dimension, sizes",
         COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nlattice:=hcp\n", "NRRD0004",
         "lattice 'hcp' not supported (cc, bcc or fcc)", COUNT},
        {"type: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nlattice:=fcc\n", "NRRD0004",
         "a multiple of 4", COUNT},
    };
    unsigned char data[COUNT * 4] = {0};
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        char *path = temp_path(), header[512], spec[128];
        snprintf(header, sizeof header, "%s\n%s\n", cases[c].magic,
                 cases[c].header ? cases[c].header : good);
        write_file(path, header, data, cases[c].data);
        snprintf(spec, sizeof spec, "nrrd:path=%s", path);
        rb_volume v;
        if (rb_volume_parse(spec, &v) != RB_ERR_INPUT) fail_msg("accepted case %zu", c);
        if (!strstr(rb_last_error(), cases[c].named))
            fail_msg("case %zu: '%s' does not name '%s'", c, rb_last_error(), cases[c].named);
        unlink(path);
    }
}

/* gzip data that is corrupt, or inflates to the wrong length, is refused at load. */
static void test_bad_gzip_refused_at_load(void **state)
{
    (void)state;
    unsigned char data[COUNT + 1], packed[COUNT * 2 + 256];
    encode(T_U8, 0, data);
    for (int t = 0; t < 2; t++) {
        size_t n = gzip(data, t == 0 ? COUNT - 1 : COUNT, packed, sizeof packed);
        if (t == 1) packed[n / 2] ^= 0x55;
        char *path = temp_path(), spec[128];
        write_file(path, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: gzip\n\n",
                   packed, n);
        snprintf(spec, sizeof spec, "nrrd:path=%s", path);
        rb_volume v;
        assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
        assert_int_equal(rb_volume_load(&v), RB_ERR_INPUT);
        assert_non_null(strstr(rb_last_error(), "gzip data"));
        rb_volume_free(&v);
        unlink(path);
    }
}

/* Samples that are not finite (NaN, infinities, a double beyond float's range) are refused
 * at load naming the first in file order, x fastest ((3, 0, 2) is 3 + 5 (0 + 4 * 2) = 43), and
 * how many there are. */
static void test_non_finite_samples_refused(void **state)
{
    (void)state;
    struct {
        const char *type;
        int bad[2];    /* indices set to bad (-1: none); all bad when both are -1 */
        double bad_value;
        const char *named;
    } cases[] = {
        {"double", {43, 59}, NAN, "sample (3, 0, 2) is nan (2 of 60 samples are not finite)"},
        {"float", {-1, -1}, INFINITY, "sample (0, 0, 0) is inf (60 of 60 samples"},
        {"double", {7, -1}, -1e300, "sample (2, 1, 0) is -inf (1 of 60 samples"},
    };
    for (size_t c = 0; c < RB_COUNT(cases); c++) {
        int f32 = strcmp(cases[c].type, "float") == 0, n = f32 ? 4 : 8;
        unsigned char data[COUNT * 8];
        for (int i = 0; i < COUNT; i++) {
            int all = cases[c].bad[0] < 0, hit = i == cases[c].bad[0] || i == cases[c].bad[1];
            double v = all || hit ? cases[c].bad_value : i * 0.25;
            uint64_t u;
            if (f32) {
                float f = (float)v;
                uint32_t w;
                memcpy(&w, &f, 4);
                u = w;
            } else {
                memcpy(&u, &v, 8);
            }
            for (int b = 0; b < n; b++) data[i * n + b] = (unsigned char)(u >> (8 * b));
        }
        char *path = temp_path(), header[256], spec[128];
        snprintf(header, sizeof header,
                 "NRRD0004\ntype: %s\ndimension: 3\nsizes: 5 4 3\nendian: little\n"
                 "encoding: raw\n\n", cases[c].type);
        write_file(path, header, data, (size_t)COUNT * n);
        snprintf(spec, sizeof spec, "nrrd:path=%s", path);
        rb_volume v;
        assert_int_equal(rb_volume_parse(spec, &v), RB_OK);
        assert_int_equal(rb_volume_load(&v), RB_ERR_INPUT);
        if (!strstr(rb_last_error(), cases[c].named) || !strstr(rb_last_error(), "nrrd '"))
            fail_msg("case %zu: '%s' does not name '%s'", c, rb_last_error(), cases[c].named);
        rb_volume_free(&v);
        unlink(path);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_type_byte_order_and_encoding),
        cmocka_unit_test(test_every_teem_type_name),
        cmocka_unit_test(test_ascii_every_type),
        cmocka_unit_test(test_ascii_refusals_name_what_was_read),
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_bcc_lattice_key),
        cmocka_unit_test(test_detached_data_file),
        cmocka_unit_test(test_refusals_name_the_field),
        cmocka_unit_test(test_bad_gzip_refused_at_load),
        cmocka_unit_test(test_non_finite_samples_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
