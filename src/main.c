/* reconbench command line (SPEC §9): picks the subcommand, decides the exit code (0 ok,
 * 1 runtime failure, 2 usage or input error). */
#include "cl.h"
#include "cli.h"
#include "commands.h"
#include "common.h"
#include "config.h"
#include "filters.h"

#include <stdio.h>
#include <string.h>

static const char usage_main[] =
    "usage: reconbench COMMAND [options]\n"
    "\n"
    "Benchmark of reconstruction filters for volume rendering (Marschner & Lobb 1994).\n"
    "\n"
    "commands:\n"
    "  list      the filter catalogue: families, parameters, defaults, domains, radius\n"
    "  devices   the OpenCL devices, numbered for --device\n"
    "  metrics   smoothing, postaliasing, overshoot and ripple of filters (metrics.csv)\n"
    "  probe     value and exact gradient of a reconstruction at given points\n"
    "  quality   error of reconstructions against the true signal (quality.csv)\n"
    "  render    isosurface image (PNG) of a reconstruction, or the paper's figures\n"
    "  time      kernel time per filter for the probe and render jobs (timings.csv)\n"
    "  profile   the filters' 1D profiles and derivatives, for plots (profiles.csv)\n"
    "  lattice   error against truth as the ml lattice gets sparser (lattice.csv)\n"
    "  resample  the volume on a new parallel lattice, separable O(r) or brute force (NRRD)\n"
    "  bench     run a study file into a results folder (--shard K/N for job arrays)\n"
    "  merge     join the shares of a sharded study run\n"
    "\n"
    "reconbench COMMAND --help shows a command's options; reconbench --version the version.\n";

static int cmd_list(int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        if (strcmp(argv[1], "--help") == 0) {
            fputs("usage: reconbench list\n\nPrints the filter catalogue.\n", stdout);
            return RB_HELP_SHOWN;
        }
        return usage_error("list", "unexpected argument", argv[1]);
    }
    rb_filter_list(stdout);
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

static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
} commands[] = {
    {"list", cmd_list},   {"devices", cmd_devices}, {"metrics", cmd_metrics},
    {"probe", cmd_probe}, {"quality", cmd_quality}, {"render", cmd_render},
    {"time", cmd_time},   {"profile", cmd_profile}, {"bench", cmd_bench},
    {"merge", cmd_merge}, {"lattice", cmd_lattice}, {"resample", cmd_resample}};

int run_command(int argc, char **argv)
{
    for (size_t i = 0; i < RB_COUNT(commands); i++)
        if (strcmp(argv[0], commands[i].name) == 0) return commands[i].run(argc, argv);
    rb_error("unknown command '%s' (commands: list, devices, metrics, probe, quality, render, "
             "time, bench, merge; see reconbench --help)",
             argv[0]);
    return RB_ERR_INPUT;
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage_main, argc < 2 ? stderr : stdout);
        return argc < 2 ? RB_ERR_INPUT : RB_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("reconbench %s\n", RB_VERSION);
        return RB_OK;
    }
    int st = run_command(argc - 1, argv + 1);
    return st == RB_HELP_SHOWN ? RB_OK : st;
}
