/* Status codes and error reporting shared by every host module. Library functions return a
 * status; only main.c turns it into an exit code (SPEC §2, §9). */
#ifndef RB_COMMON_H
#define RB_COMMON_H

#include <stddef.h>

enum {
    RB_OK = 0,
    RB_ERR_RUNTIME = 1, /* OpenCL, I/O or memory failure */
    RB_ERR_INPUT = 2,   /* bad user input: spec, argument, file content */
    RB_HELP_SHOWN = 3   /* not a failure: --help printed the usage, nothing else was done */
};

/* Prints one line "reconbench: <message>" on stderr. */
void rb_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The last message rb_error printed (without the prefix), "" before any: a study records why
 * a job failed. */
const char *rb_last_error(void);

/* Reports "out of memory for WHAT" and returns RB_ERR_RUNTIME. */
int rb_no_memory(const char *what);

/* Sorts v ascending; the median of sorted values (mean of the middle two for even n). */
void rb_sort_doubles(double *v, size_t n);
double rb_median_of_sorted(const double *v, size_t n);

/* Number of elements of a static array. */
#define RB_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* The whole file (at most 128 MiB) as a NUL-terminated string to free, or NULL (errno says
 * why where the system did). Reads in chunks, so a pipe works too. */
char *rb_read_file(const char *path);

/* mkdir -p of path's folders (all of path when whole, else up to its last '/'); a status with
 * a message naming the folder that could not be made. */
int rb_make_folders(const char *path, int whole);

/* Monotonic seconds, for progress and reports (never for pass/fail). */
double rb_seconds(void);

#endif
