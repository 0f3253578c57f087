/* CSV in and out (SPEC §8): RFC 4180 fields, round-trip numbers, and output files written to
 * a temporary beside the target and renamed, so a failed run never leaves half a file. */
#ifndef RB_CSV_H
#define RB_CSV_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *fp;
    char *path; /* target, NULL for stdout */
    char *tmp;  /* temporary beside it; NULL when the target is written directly */
} rb_output;

/* Opens the output: stdout for NULL or "-"; the target itself when it exists and is not a
 * regular file (a device such as /dev/full or /dev/stdout, a FIFO), which must never be
 * replaced; else a temporary in the target's folder. */
int rb_output_open(rb_output *out, const char *path);

/* Flushes and closes; renames the temporary onto the target. Reports a failed write. */
int rb_output_commit(rb_output *out);

/* Drops the temporary (after an error); the target is left as it was. */
void rb_output_abort(rb_output *out);

/* One field, quoted when it holds a comma, quote or line break. */
void rb_csv_field(FILE *fp, const char *text);

/* A number in the shortest form that reads back exactly; nothing for NaN (no value). */
void rb_csv_number(FILE *fp, double v);

/* Numbers, each after a comma (a row's remaining cells). */
void rb_csv_numbers(FILE *fp, const double *v, size_t n);

/* A float value in the shortest form that reads back as the same float. */
void rb_csv_float(FILE *fp, float v);

/* A number rounded to `places` decimal places, in the shortest form (rb_format_rounded). */
void rb_csv_rounded(FILE *fp, double v, int places);

/* Reads a points file: header `x,y,z`, then at least one line of three finite numbers. *xyz receives
 * 3 * count doubles (malloc'd). Errors name the file, the line and the bad text. */
int rb_csv_read_points(const char *path, double **xyz, size_t *count);

#endif
