/* Shared pieces of the subcommands (SPEC §9): the option core, argument checks with one-line
 * messages, filter lists from --filter and --sweep. Only main.c decides exit codes; these
 * return the status codes of common.h. */
#ifndef RB_CLI_H
#define RB_CLI_H

#include "catalogue/storage.h"
#include "catalogue/catalogue.h"
#include "device/cl.h"
#include "io/csv.h"
#include "jobs/reconstruction.h"
#include "jobs/render.h"
#include "study/timing.h"

#include <getopt.h>
#include <stddef.h>

/* Message "WHAT 'TEXT' for COMMAND (see reconbench COMMAND --help)"; RB_ERR_INPUT. */
int usage_error(const char *command, const char *what, const char *text);

/* Strict integer / number / WxH size arguments; the message names flag and text. */
int parse_count(const char *text, const char *flag, long lo, long hi, long *out);
int parse_real(const char *text, const char *flag, double lo, double hi, double *out);
int parse_size(const char *text, int *w, int *h);

/* --sizes LO:HI:STEP (lattice sizes): whole numbers, 4 <= LO <= HI <= 256, STEP >= 1. */
int parse_sizes(const char *text, int *lo, int *hi, int *step);

/* parse_count into a size_t (point counts). */
int parse_amount(const char *text, const char *flag, long lo, long hi, size_t *out);

/* The samples of a loaded volume stored and decoded as s says, its bits per sample into *bits
 * and on stderr (a status, with a message). */
int cli_store_samples(const rb_storage *s, rb_volume *v, double *bits);

/* --device-type stored (stored 1): the device reads the u8/u16 samples of storage s as such
 * (rb_reconstruction_set_stored; another storage cli_parse_options has refused). */
int cli_device_type(rb_reconstruction *r, const rb_storage *s, int stored);

/* Before any work: whether --device-type stored (stored 1) can serve filter f (NULL: exact;
 * spec its name) with the gradient mode; a one-line refusal if not. */
int cli_check_device_type(const rb_filter *f, const char *spec, int gradient, int stored);

/* A job set up on the device (j) run as --repeat asks: once (repeat 0), or a warm-up and
 * `repeat` timed runs (rb_time_repeat, the rounds of reconbench time), their statistics into
 * *t with `evaluations` a run. Either way j's result then holds what the job computes. */
int cli_run_job(rb_cl *cl, rb_cl_job *j, long repeat, double evaluations, rb_timing *t);

/* The one line --repeat prints on stderr, the same for probe, render and resample
 * (docs/commands.md): "COMMAND: WHAT: median M ms over R runs (interval L to H ms at C %;
 * min A, max B) = N ns a UNIT on DEVICE", then note (or nothing). */
void cli_report_timing(const char *command, const char *what, const char *unit,
                       const rb_timing *t, const rb_cl *cl, const char *note);

/* --edge zero|clamp into RB_EDGE_ZERO or RB_EDGE_CLAMP. */
int parse_edge(const char *text, const char *command, int *edge);

/* --filter and --sweep, in the order given. */
typedef struct {
    const char *filters[256], *sweeps[16];
    int nfilters, nsweeps;
} cli_filters;

int cli_add_filter(cli_filters *set, const char *command, const char *spec);
int cli_add_sweep(cli_filters *set, const char *command, const char *name);

/* Every filter of the set, parsed before any work is done (*list malloc'd). */
int collect_filters(const cli_filters *set, rb_filter **list, int *count);

/* The filter (or exact, the volume's analytic signal, for a volume that has one) and the
 * volume (parsed, not loaded) of a probe or render. */
int cli_reconstruction_inputs(const char *filter_spec, const char *volume_spec, rb_filter *filter,
                              int *exact, rb_volume *v);

/* What the subcommands over a filter list share: the filters (parsed, with the device index,
 * before any work: cli_session_begin), the device and the output (opened by
 * cli_session_open, once the command's own inputs are checked), and their release
 * (cli_session_end: the output removed unless committed). */
typedef struct {
    rb_filter *filters;
    int count, device;
    rb_cl cl;
    rb_output out;
} cli_session;

int cli_session_begin(cli_session *s, const cli_filters *set, const char *device);
int cli_session_open(cli_session *s, const char *kernels, const char *output);
void cli_session_end(cli_session *s);

/* Where the options that several subcommands share go. The option core offers each one only to
 * a subcommand that gives its place (NULL: it has no such option); -o and --help every
 * subcommand has, so output must be given. */
typedef struct {
    const char **output;      /* -o FILE */
    const char **device;      /* --device N */
    const char **kernels;     /* --kernels DIR */
    cli_filters *filters;     /* --filter SPEC and --sweep NAME, repeatable, in order */
    const char **filter;      /* --filter SPEC, once: a second one is refused */
    const char **volume;      /* --volume SPEC */
    int *edge;                /* --edge zero|clamp */
    int *gradient;            /* --gradient exact|central|lattice (RB_GRADIENT_*) */
    rb_storage *storage;      /* --storage f32|u16|u8|zfp:... (catalogue/storage.h) */
    int *device_type;         /* --device-type f32|stored: 0, 1 */
    long *repeat;             /* --repeat R, 1 to 1000 */
    unsigned long long *seed; /* --seed S, 0 to 2^62 */
    rb_camera *image;         /* --size WxH: the image's width and height */
    double *box;              /* --box B, 1e-3 to 1 */
    int *first_operand;       /* argv index of the first operand; NULL: operands are refused */
} cli_places;

/* A subcommand as the option core sees it: its name, its usage, the options only it has. */
typedef struct {
    const char *name;                               /* for "... for NAME (see reconbench NAME --help)" */
    const char *usage;                              /* what --help and -h print */
    const struct option *options;                   /* its own, {0}-ended; val < 256, not 'o', 'h' */
    int (*own)(int c, const char *arg, void *args); /* takes one of its own into args; a status */
} cli_command;

/* Parses argv[1..] (argv[0] is the subcommand): the shared options into their places, the
 * subcommand's own by own(val, optarg, args), in the order given. RB_OK, RB_HELP_SHOWN, or
 * RB_ERR_INPUT after a one-line message (missing value, unknown option, unexpected argument). */
int cli_parse_options(int argc, char **argv, const cli_command *command, const cli_places *places,
                      void *args);

#endif
