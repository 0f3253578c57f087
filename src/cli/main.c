/* reconbench command line (SPEC §9): picks the subcommand, decides the exit code (0 ok,
 * 1 runtime failure, 2 usage or input error). */
#include "cli/commands.h"
#include "common.h"
#include "config.h"

#include <stdio.h>
#include <string.h>

/* reconbench --help: this, the command table's lines, then usage_tail. */
static const char usage_head[] =
    "usage: reconbench COMMAND [options]\n"
    "\n"
    "Benchmark of reconstruction filters for volume rendering (Marschner & Lobb 1994).\n"
    "\n"
    "commands:\n";

static const char usage_tail[] =
    "\n"
    "reconbench COMMAND --help shows a command's options; reconbench --version the version.\n";

static void print_usage(FILE *fp)
{
    fputs(usage_head, fp);
    print_command_summaries(fp);
    fputs(usage_tail, fp);
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        print_usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? RB_ERR_INPUT : RB_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("reconbench %s\n", RB_VERSION);
        return RB_OK;
    }
    int st = run_command(argc - 1, argv + 1);
    return st == RB_HELP_SHOWN ? RB_OK : st;
}
