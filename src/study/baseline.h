/* Baselines timed in the same rounds as the kernels (issue 15): a program that evaluates the
 * probe its own way (bench/baseline_omp.c, bench/baseline_scipy.py), run once as a child
 * process and driven over its standard input and output, one line each way:
 *
 *   baseline -> `implementations NAME...`              on start: what it offers
 *   `prepare NAME JOB SPEC POINTS` -> `ready ID`        set up job (probe or probe-value) of
 *                               | `declined REASON`    filter SPEC at the POINTS first seeded
 *                                                      points of rb_probe_random_points(., 1)
 *   `run ID` -> `ms MS`                                one run, its wall time
 *   either may answer `error MESSAGE`; end of input: the baseline exits.
 *
 * The child gets OMP_WAIT_POLICY=passive, so that its idle threads do not spin while the
 * kernels run. */
#ifndef RB_BASELINE_H
#define RB_BASELINE_H

#include <stdio.h>
#include <sys/types.h>

#define RB_BASELINE_MAX_IMPLEMENTATIONS 4

typedef struct {
    const char *command; /* run by /bin/sh -c */
    pid_t pid;
    FILE *to, *from;
    int count;           /* implementations */
    char names[RB_BASELINE_MAX_IMPLEMENTATIONS][64];
} rb_baseline;

/* Starts the command and reads what it offers. RB_ERR_RUNTIME, naming the command, if it
 * cannot start or answers otherwise. */
int rb_baseline_start(rb_baseline *b, const char *command);

/* Sets up the job of a filter (canonical spec) in implementation `impl`: *id, or -1 where the
 * baseline declines it (the reason on stderr). */
int rb_baseline_prepare(rb_baseline *b, int impl, const char *job, const char *spec,
                        size_t points, int *id);

/* One run of a prepared job; *ms: its wall time as the baseline measured it. */
int rb_baseline_run(rb_baseline *b, int id, double *ms);

/* Ends the child (closes its input, waits for it). Safe on a zeroed or stopped baseline. */
void rb_baseline_stop(rb_baseline *b);

#endif
