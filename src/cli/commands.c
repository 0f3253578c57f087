/* The command table (commands.h) with its functions: the dispatch, and list and devices, the
 * two commands without options. */
#include "cli/commands.h"

#include "device/cl.h"
#include "cli/cli.h"
#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/sweeps.h"
#include "io/columns.h"

#include <string.h>

static int cmd_list(int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench list\n\nPrints the filter catalogue and its sweeps.\n", stdout);
            return RB_HELP_SHOWN;
        }
        return usage_error("list", "unexpected argument", argv[1]);
    }
    rb_filter_list(stdout);
    fputc('\n', stdout);
    rb_sweep_list(stdout);
    return RB_OK;
}

static int cmd_devices(int argc, char **argv)
{
    if (argc > 1) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench devices\n\nLists OpenCL devices with the index that "
                  "--device N and RECONBENCH_DEVICE take.\n",
                  stdout);
            return RB_HELP_SHOWN;
        }
        return usage_error("devices", "unexpected argument", argv[1]);
    }
    return rb_cl_list_devices(stdout);
}

static int cmd_columns(int argc, char **argv)
{
    int markdown = argc > 1 && strcmp(argv[1], "--markdown") == 0;
    if (argc > 1 + markdown) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench columns [--markdown]\n\nPrints the schema of every CSV "
                  "(file,column,unit,meaning);\n  --markdown  as results/COLUMNS.md\n",
                  stdout);
            return RB_HELP_SHOWN;
        }
        return usage_error("columns", "unexpected argument (allowed: --markdown)", argv[1 + markdown]);
    }
    if (markdown) rb_columns_write_markdown(stdout);
    else rb_columns_write_csv(stdout);
    return RB_OK;
}

#define RUN_BY(function) function
static const rb_command commands[] = {RB_COMMAND_ROWS(RUN_BY)};

int run_command(int argc, char **argv)
{
    for (size_t i = 0; i < RB_COUNT(commands); i++)
        if (strcmp(argv[0], commands[i].name) == 0) return commands[i].run(argc, argv);
    char names[512];
    size_t used = 0;
    for (size_t i = 0; i < RB_COUNT(commands) && used < sizeof names; i++)
        used += (size_t)snprintf(names + used, sizeof names - used, "%s%s", i ? ", " : "",
                                 commands[i].name);
    rb_error("unknown command '%s' (commands: %s; see reconbench --help)", argv[0], names);
    return RB_ERR_INPUT;
}

void print_command_summaries(FILE *fp)
{
    for (size_t i = 0; i < RB_COUNT(commands); i++)
        fprintf(fp, "  %-10s%s\n", commands[i].name, commands[i].summary);
}
