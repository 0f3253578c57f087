/* The sweeps: named lists of filters (--sweep), one table of them, and the paper's Table 1,
 * whose filters are one of them. */
#ifndef RB_SWEEPS_H
#define RB_SWEEPS_H

#include "kernels/filters.h"

#include <stdio.h>

/* The filters of the sweep called name into *out (malloc'd), their count; a filter once a
 * sweep. RB_ERR_INPUT for an unknown name (the message lists the known ones). */
int rb_sweep(const char *name, rb_filter **out, int *count);

/* Prints every sweep's name and what it holds, as `reconbench list` ends. */
void rb_sweep_list(FILE *out);

/* The wsinc radii in [lo, hi] where h^(1, 0, 0) = 0 (sample-frequency ripple vanishes),
 * bracketed on a 0.02 grid and refined by bisection; returns how many (at most cap). */
int rb_wsinc_zero_radii(double lo, double hi, double *radii, int cap);

/* Table 1 of the paper: the filters and their printed values. */
typedef struct {
    const char *spec;
    const char *smoothing, *postaliasing; /* as printed */
} rb_table1_row;
const rb_table1_row *rb_table1(int *count);

#endif
