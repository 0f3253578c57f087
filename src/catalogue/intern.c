#include "catalogue/intern.h"

#include <stdlib.h>
#include <string.h>

typedef struct entry {
    struct entry *next;
    size_t n;
    double values[];
} entry;

static entry *tables; /* reachable to the end: not a leak */

const double *rb_table_intern(const double *values, size_t n)
{
    for (entry *e = tables; e; e = e->next)
        if (e->n == n && memcmp(e->values, values, n * sizeof *values) == 0) return e->values;
    entry *e = malloc(sizeof *e + n * sizeof *values);
    if (!e) return NULL;
    e->n = n;
    memcpy(e->values, values, n * sizeof *values);
    e->next = tables;
    tables = e;
    return e->values;
}
