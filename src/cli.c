#include "cli.h"

#include "common.h"
#include "metrics.h"
#include "kernels/reconstruct.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int usage_error(const char *command, const char *what, const char *text)
{
    rb_error("%s '%s' for %s (see reconbench %s --help)", what, text, command, command);
    return RB_ERR_INPUT;
}

int parse_count(const char *text, const char *flag, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end || errno || v < lo || v > hi) {
        rb_error("bad value '%s' for %s (expected an integer from %ld to %ld)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

int parse_real(const char *text, const char *flag, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno || !(v >= lo && v <= hi)) {
        rb_error("bad value '%s' for %s (expected a number from %g to %g)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

/* WxH, each 1..16384. */
int parse_size(const char *text, int *w, int *h)
{
    long a, b;
    char *x = strchr(text, 'x'), first[32];
    if (!x || (size_t)(x - text) >= sizeof first) goto bad;
    memcpy(first, text, (size_t)(x - text));
    first[x - text] = '\0';
    char *end;
    errno = 0;
    a = strtol(first, &end, 10);
    if (end == first || *end || errno) goto bad;
    b = strtol(x + 1, &end, 10);
    if (end == x + 1 || *end || errno) goto bad;
    if (a < 1 || b < 1 || a > 16384 || b > 16384) goto bad;
    *w = (int)a;
    *h = (int)b;
    return RB_OK;
bad:
    rb_error("bad --size '%s' (expected WxH, each from 1 to 16384)", text);
    return RB_ERR_INPUT;
}

int cli_add_filter(cli_filters *set, const char *command, const char *spec)
{
    if (set->nfilters == (int)RB_COUNT(set->filters))
        return usage_error(command, "too many filters at", spec);
    set->filters[set->nfilters++] = spec;
    return RB_OK;
}

int cli_add_sweep(cli_filters *set, const char *command, const char *name)
{
    if (set->nsweeps == (int)RB_COUNT(set->sweeps))
        return usage_error(command, "too many sweeps at", name);
    set->sweeps[set->nsweeps++] = name;
    return RB_OK;
}

/* The filters of --filter and --sweep, in the order given (all parsed before any work). */
int collect_filters(const cli_filters *a, rb_filter **list, int *count)
{
    *list = malloc((a->nfilters ? a->nfilters : 1) * sizeof **list);
    *count = 0;
    if (!*list) return RB_ERR_RUNTIME;
    for (int i = 0; i < a->nfilters; i++)
        if (rb_filter_parse(a->filters[i], &(*list)[(*count)++])) return RB_ERR_INPUT;
    for (int i = 0; i < a->nsweeps; i++) {
        rb_filter *sweep;
        int n, st = rb_metrics_sweep(a->sweeps[i], &sweep, &n);
        if (st) return st;
        rb_filter *grown = realloc(*list, (*count + n) * sizeof **list);
        if (!grown) {
            free(sweep);
            return RB_ERR_RUNTIME;
        }
        *list = grown;
        memcpy(*list + *count, sweep, n * sizeof *sweep);
        *count += n;
        free(sweep);
    }
    return RB_OK;
}



int parse_edge(const char *text, const char *command, int *edge)
{
    if (strcmp(text, "zero") == 0) *edge = RB_EDGE_ZERO;
    else if (strcmp(text, "clamp") == 0) *edge = RB_EDGE_CLAMP;
    else return usage_error(command, "bad --edge (allowed: zero, clamp)", text);
    return RB_OK;
}
