#include "common.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static char last_error[1024];

void rb_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_error, sizeof last_error, fmt, ap);
    va_end(ap);
    fprintf(stderr, "reconbench: %s\n", last_error);
}

const char *rb_last_error(void) { return last_error; }

int rb_no_memory(const char *what)
{
    rb_error("out of memory for %s", what);
    return RB_ERR_RUNTIME;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void rb_sort_doubles(double *v, size_t n) { qsort(v, n, sizeof *v, compare_double); }

double rb_median_of_sorted(const double *v, size_t n)
{
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

char *rb_read_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 4096, len = 0, n;
    char *text = malloc(cap + 1);
    while (text && (n = fread(text + len, 1, cap - len, fp)) > 0) {
        len += n;
        if (len == cap) {
            char *grown = cap < (1u << 26) ? realloc(text, 2 * cap + 1) : NULL;
            if (!grown) {
                free(text);
                text = NULL;
                break;
            }
            text = grown;
            cap *= 2;
        }
    }
    fclose(fp);
    if (text) text[len] = '\0';
    return text;
}

double rb_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* mkdir -p of path's folders (all of path when whole). */
int rb_make_folders(const char *path, int whole)
{
    char buf[4200];
    snprintf(buf, sizeof buf, "%s", path);
    if (!whole) {
        char *slash = strrchr(buf, '/');
        if (!slash) return RB_OK;
        *slash = '\0';
    }
    if (!buf[0]) return RB_OK;
    for (char *p = buf + 1;; p++) {
        char keep = *p;
        if (keep == '/' || keep == '\0') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                rb_error("cannot create folder '%s': %s", buf, strerror(errno));
                return RB_ERR_RUNTIME;
            }
            *p = keep;
        }
        if (keep == '\0') return RB_OK;
    }
}
