/* The study (SPEC §8): a plain-text file, one job a line (a reconbench command without -o for
 * the CSV commands), `#` comments. Running it writes each job's CSV into DIR/jobs/ and joins
 * them, in line order, into one DIR/TABLE a table of the command table (commands.h). */
#ifndef RB_STUDY_H
#define RB_STUDY_H

#include <stddef.h>

#define RB_JOB_MAX_ARGS 128

typedef struct {
    int line;                      /* in the study file */
    int argc;
    char *argv[RB_JOB_MAX_ARGS];   /* argv[0] is the command */
    char *text;                    /* the line, for progress and messages */
} rb_study_job;

typedef struct {
    rb_study_job *jobs;
    int count;
    char *storage;
} rb_study;

/* Words whose value is a path a job writes, relative to the results folder: -o (a render's
 * image, or with --paper-figures its folder) and --images (precision's folder of images). */
#define RB_STUDY_PATH_FLAGS 2
extern const char *const rb_study_path_flags[RB_STUDY_PATH_FLAGS];

/* Reads and checks a study file: known commands only; CSV commands must not name -o; every
 * path flag written "FLAG PATH", PATH relative with no ".." component (inside the results
 * folder). */
int rb_study_read(const char *path, rb_study *s);
void rb_study_free(rb_study *s);

/* The CSV a job's output joins ("metrics.csv", ...; "table1.csv" for metrics --table1), or
 * NULL for render. */
const char *rb_study_table(int argc, char **argv);

/* Room for every table a study joins (commands.h has six). */
#define RB_STUDY_TABLES_MAX 16

/* The tables a study joins, in the command table's order, into tables; how many (<= most). */
int rb_study_tables(const char **tables, int most);

/* Joins DIR/jobs/NNNN-TABLE into DIR/TABLE for every table (header once, rows in job order),
 * then, unless keep, removes DIR/jobs (its job files and the jobs' .done records). */
int rb_study_merge(const char *dir, int keep);

#endif
