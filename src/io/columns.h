/* The one schema of every CSV reconbench and its report write: each table's columns in order,
 * and for each column name its unit and meaning. Every writer takes its header from here, and
 * results/COLUMNS.md (reconbench columns --markdown) is generated from it, so a column cannot
 * be written without being documented, nor one quantity carry two names. */
#ifndef RB_COLUMNS_H
#define RB_COLUMNS_H

#include <stdio.h>

/* The tables, one a file. */
typedef enum {
    RB_TABLE_METRICS,
    RB_TABLE_TABLE1,
    RB_TABLE_QUALITY,
    RB_TABLE_TIMINGS,
    RB_TABLE_PROFILES,
    RB_TABLE_LATTICE,
    RB_TABLE_PRECISION,
    RB_TABLE_PROBE,
    RB_TABLE_SUMMARY,
    RB_TABLE_PERF,
    RB_TABLE_RESAMPLE,
    RB_TABLE_RUN,
    RB_TABLE_RUN_LINES,
    RB_TABLE_COUNT
} rb_table;

/* Writes the table's header row (names joined by commas, then a newline). */
void rb_columns_write_header(FILE *fp, rb_table table);

/* The schema as CSV: file,column,unit,meaning, one row per column of every table in order
 * (what bench/report.py takes its own tables' headers from). */
void rb_columns_write_csv(FILE *fp);

/* The schema as results/COLUMNS.md: the conventions, then a section a table. */
void rb_columns_write_markdown(FILE *fp);

#endif
