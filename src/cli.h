/* Shared pieces of the subcommands (SPEC §9): argument checks with one-line messages, filter
 * lists from --filter and --sweep, timing helpers. Only main.c decides exit codes; these
 * return the status codes of common.h. */
#ifndef RB_CLI_H
#define RB_CLI_H

#include "filters.h"

/* Message "WHAT 'TEXT' for COMMAND (see reconbench COMMAND --help)"; RB_ERR_INPUT. */
int usage_error(const char *command, const char *what, const char *text);

/* Strict integer / number / WxH size arguments; the message names flag and text. */
int parse_count(const char *text, const char *flag, long lo, long hi, long *out);
int parse_real(const char *text, const char *flag, double lo, double hi, double *out);
int parse_size(const char *text, int *w, int *h);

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


#endif
