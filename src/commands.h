/* The subcommands: each parses its own arguments and returns a status of common.h, which
 * main() turns into the exit code. */
#ifndef RB_COMMANDS_H
#define RB_COMMANDS_H

int cmd_probe(int argc, char **argv);
int cmd_metrics(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_quality(int argc, char **argv);
int cmd_time(int argc, char **argv);
int cmd_profile(int argc, char **argv);
int cmd_lattice(int argc, char **argv);
int cmd_resample(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_merge(int argc, char **argv);

/* Runs the subcommand argv[0] (for the study runner); RB_ERR_INPUT if unknown. */
int run_command(int argc, char **argv);

#endif
