#include "io/csv.h"

#include "common.h"
#include "io/number.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int rb_output_open(rb_output *out, const char *path)
{
    memset(out, 0, sizeof *out);
    if (!path || strcmp(path, "-") == 0) {
        out->fp = stdout;
        return RB_OK;
    }
    size_t len = strlen(path);
    struct stat st;
    out->path = strdup(path);
    if (out->path && stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode)) errno = EISDIR;
        else if ((out->fp = fopen(path, "w"))) return RB_OK;
        rb_error("cannot write '%s': %s", path, strerror(errno));
        rb_output_abort(out);
        return RB_ERR_RUNTIME;
    }
    out->tmp = malloc(len + 16);
    if (!out->path || !out->tmp) {
        rb_output_abort(out);
        rb_error("out of memory");
        return RB_ERR_RUNTIME;
    }
    snprintf(out->tmp, len + 16, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(out->tmp);
    mode_t mask = umask(0); /* mkstemp makes 0600: give the file the mode a plain open would */
    umask(mask);
    if (fd >= 0) fchmod(fd, 0666 & ~mask);
    if (fd < 0 || !(out->fp = fdopen(fd, "w"))) {
        rb_error("cannot write '%s': %s", path, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(out->tmp);
        }
        free(out->tmp);
        out->tmp = NULL;
        rb_output_abort(out);
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

int rb_output_commit(rb_output *out)
{
    int failed = fflush(out->fp) != 0 || ferror(out->fp);
    int err = errno;
    if (!out->path) return failed ? (rb_error("cannot write to stdout"), RB_ERR_RUNTIME) : RB_OK;
    if (fclose(out->fp) != 0 && !failed) failed = 1, err = errno;
    out->fp = NULL;
    if (!failed && out->tmp && rename(out->tmp, out->path) != 0) failed = 1, err = errno;
    if (failed) {
        rb_error("cannot write '%s': %s", out->path, strerror(err));
        rb_output_abort(out);
        return RB_ERR_RUNTIME;
    }
    free(out->tmp);
    free(out->path);
    memset(out, 0, sizeof *out);
    return RB_OK;
}

void rb_output_abort(rb_output *out)
{
    if (out->fp && out->fp != stdout) fclose(out->fp);
    if (out->tmp) unlink(out->tmp);
    free(out->tmp);
    free(out->path);
    memset(out, 0, sizeof *out);
}

void rb_csv_field(FILE *fp, const char *text)
{
    if (!strpbrk(text, ",\"\r\n")) {
        fputs(text, fp);
        return;
    }
    fputc('"', fp);
    for (const char *c = text; *c; c++) {
        if (*c == '"') fputc('"', fp);
        fputc(*c, fp);
    }
    fputc('"', fp);
}

void rb_csv_number(FILE *fp, double v)
{
    if (isnan(v)) return; /* no value: an empty cell */
    char buf[40];
    rb_format_double(buf, sizeof buf, v);
    fputs(buf, fp);
}

void rb_csv_numbers(FILE *fp, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        fputc(',', fp);
        rb_csv_number(fp, v[i]);
    }
}

void rb_csv_float(FILE *fp, float v)
{
    char buf[40];
    rb_format_float(buf, sizeof buf, v);
    fputs(buf, fp);
}

void rb_csv_rounded(FILE *fp, double v, int places)
{
    char buf[40];
    rb_format_rounded(buf, sizeof buf, v, places);
    fputs(buf, fp);
}

/* Strips a trailing CR (files from Windows) and, on the first line, a UTF-8 BOM. */
static char *clean_line(char *line, ssize_t *len, int first)
{
    if (*len > 0 && line[*len - 1] == '\n') line[--*len] = '\0';
    if (*len > 0 && line[*len - 1] == '\r') line[--*len] = '\0';
    if (first && strncmp(line, "\xEF\xBB\xBF", 3) == 0) return line + 3;
    return line;
}

static int parse_point(char *line, const char *path, size_t lineno, double *xyz)
{
    static const char *const names[3] = {"x", "y", "z"};
    char shown[64]; /* the line as it was, for messages: parsing cuts it at the commas */
    snprintf(shown, sizeof shown, "%s", line);
    char *field = line;
    for (int a = 0; a < 3; a++) {
        char *comma = strchr(field, ',');
        if ((a < 2) != (comma != NULL)) {
            rb_error("points file '%s' line %zu: expected 3 fields x,y,z, got '%s'", path,
                     lineno, shown);
            return RB_ERR_INPUT;
        }
        if (comma) *comma = '\0';
        char *end;
        errno = 0;
        xyz[a] = strtod(field, &end);
        if (end == field || *end != '\0' || !isfinite(xyz[a]) || errno == ERANGE) {
            rb_error("points file '%s' line %zu: %s='%.60s' is not a finite number", path,
                     lineno, names[a], field);
            return RB_ERR_INPUT;
        }
        if (comma) field = comma + 1;
    }
    return RB_OK;
}

static int grow(double **xyz, size_t *cap, size_t count)
{
    if (count < *cap) return RB_OK;
    size_t next = *cap ? 2 * *cap : 1024;
    double *p = realloc(*xyz, next * 3 * sizeof(double));
    if (!p) return RB_ERR_RUNTIME;
    *xyz = p;
    *cap = next;
    return RB_OK;
}

int rb_csv_read_points(const char *path, double **xyz, size_t *count)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        rb_error("cannot open points file '%s': %s", path, strerror(errno));
        return RB_ERR_INPUT;
    }
    char *buf = NULL;
    size_t bufcap = 0, cap = 0, lineno = 0;
    ssize_t len;
    int st = RB_OK, header = 0;
    *xyz = NULL;
    *count = 0;
    while (st == RB_OK && (len = getline(&buf, &bufcap, fp)) >= 0) {
        char *line = clean_line(buf, &len, lineno++ == 0);
        if (!header) {
            header = 1;
            if (strcmp(line, "x,y,z") != 0) {
                rb_error("points file '%s': header is '%.60s', expected 'x,y,z'", path, line);
                st = RB_ERR_INPUT;
            }
        } else if (*line != '\0') {
            if (grow(xyz, &cap, *count)) {
                rb_error("out of memory reading '%s'", path);
                st = RB_ERR_RUNTIME;
            } else {
                st = parse_point(line, path, lineno, *xyz + 3 * *count);
                *count += st == RB_OK;
            }
        }
    }
    if (st == RB_OK && !header) {
        rb_error("points file '%s' is empty, expected a header 'x,y,z'", path);
        st = RB_ERR_INPUT;
    } else if (st == RB_OK && *count == 0) {
        rb_error("points file '%s' has a header but no points", path);
        st = RB_ERR_INPUT;
    }
    free(buf);
    fclose(fp);
    if (st != RB_OK) {
        free(*xyz);
        *xyz = NULL;
        *count = 0;
    }
    return st;
}
