/* The subcommands and the one table of them. Each parses its own arguments and returns a status
 * of common.h, which main() turns into the exit code. From the table come the dispatch, the
 * command list of reconbench --help and of the unknown-command message, and what a study may
 * run and which CSV each of its jobs joins. */
#ifndef RB_COMMANDS_H
#define RB_COMMANDS_H

#include <stdio.h>

/* One subcommand. */
typedef struct {
    const char *name;                  /* as typed: reconbench NAME */
    int (*run)(int argc, char **argv); /* argv[0] is NAME; a status (RB_HELP_SHOWN after --help) */
    const char *summary;               /* its line in reconbench --help */
    int in_study;                      /* a study line may run it */
    const char *csv;                   /* the table its rows join in a study; NULL: none (images) */
    struct {
        const char *flag, *csv;
    } csv_by_flag; /* with this flag, its rows join that table instead */
} rb_command;

/* The table's rows, in the order of reconbench --help; a new command is one more row. RUN(f)
 * names the function that runs it: the dispatcher (commands.c) expands it to f, the study
 * reader (study.c, in the core library, linked without the subcommands into the tests and
 * the fuzz target) to NULL. */
#define RB_COMMAND_ROWS(RUN)                                                                       \
    {.name = "list", .run = RUN(cmd_list),                                                         \
     .summary = "the filter catalogue: families, parameters, defaults, domains, radius; sweeps"},          \
    {.name = "devices", .run = RUN(cmd_devices),                                                   \
     .summary = "the OpenCL devices, numbered for --device"},                                      \
    {.name = "metrics", .run = RUN(cmd_metrics),                                                   \
     .summary = "smoothing, postaliasing, overshoot and ripple of filters (metrics.csv)",          \
     .in_study = 1, .csv = "metrics.csv", .csv_by_flag = {"--table1", "table1.csv"}},              \
    {.name = "probe", .run = RUN(cmd_probe),                                                       \
     .summary = "value and exact gradient of a reconstruction at given points"},                   \
    {.name = "quality", .run = RUN(cmd_quality),                                                   \
     .summary = "error of reconstructions against the true signal (quality.csv)",                  \
     .in_study = 1, .csv = "quality.csv"},                                                         \
    {.name = "render", .run = RUN(cmd_render),                                                     \
     .summary = "isosurface image (PNG) of a reconstruction, or the paper's figures",              \
     .in_study = 1},                                                                               \
    {.name = "time", .run = RUN(cmd_time),                                                         \
     .summary = "kernel time per filter of the probe, render and resample jobs (timings.csv)",              \
     .in_study = 1, .csv = "timings.csv"},                                                         \
    {.name = "profile", .run = RUN(cmd_profile),                                                   \
     .summary = "the filters' 1D profiles and derivatives, for plots (profiles.csv)",              \
     .in_study = 1, .csv = "profiles.csv"},                                                        \
    {.name = "lattice", .run = RUN(cmd_lattice),                                                   \
     .summary = "error against truth as the ml lattice gets sparser (lattice.csv)",                \
     .in_study = 1, .csv = "lattice.csv"},                                                         \
    {.name = "precision", .run = RUN(cmd_precision),                                               \
     .summary = "error against bits as the samples are stored narrower or compressed (precision.csv)", \
     .in_study = 1, .csv = "precision.csv"},                                                       \
    {.name = "resample", .run = RUN(cmd_resample),                                                 \
     .summary = "the volume on a new parallel lattice, separable O(r) or brute force (NRRD)"},     \
    {.name = "bench", .run = RUN(cmd_bench),                                                       \
     .summary = "run a study file into a results folder (--shard K/N for job arrays)"},            \
    {.name = "merge", .run = RUN(cmd_merge), .summary = "join the shares of a sharded study run"}, \
    {.name = "columns", .run = RUN(cmd_columns),                                                   \
     .summary = "the schema of every CSV: columns, units, meanings (results/COLUMNS.md)"}

/* The subcommands of the table (list and devices are commands.c's own). */
int cmd_probe(int argc, char **argv);
int cmd_metrics(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_quality(int argc, char **argv);
int cmd_time(int argc, char **argv);
int cmd_profile(int argc, char **argv);
int cmd_lattice(int argc, char **argv);
int cmd_precision(int argc, char **argv);
int cmd_resample(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_merge(int argc, char **argv);

/* Runs the subcommand argv[0] (main, the study runner); RB_ERR_INPUT if unknown. */
int run_command(int argc, char **argv);

/* The table as the command lines of reconbench --help: "  NAME      SUMMARY". */
void print_command_summaries(FILE *fp);

#endif
