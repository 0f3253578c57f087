#include "cli/cli.h"

#include "common.h"
#include "catalogue/sweeps.h"
#include "jobs/metrics.h"
#include "kernels/reconstruct.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int usage_error(const char *command, const char *what, const char *text)
{
    rb_error("%s '%s' for %s (see reconbench %s --help)", what, text, command, command);
    return RB_ERR_INPUT;
}

int parse_count(const char *text, const char *flag, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end || errno || v < lo || v > hi) {
        rb_error("bad value '%s' for %s (expected an integer from %ld to %ld)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

int parse_real(const char *text, const char *flag, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno || !(v >= lo && v <= hi)) {
        rb_error("bad value '%s' for %s (expected a number from %g to %g)", text, flag, lo, hi);
        return RB_ERR_INPUT;
    }
    *out = v;
    return RB_OK;
}

/* WxH, each 1..16384. */
int parse_size(const char *text, int *w, int *h)
{
    long a, b;
    char *x = strchr(text, 'x'), first[32];
    if (!x || (size_t)(x - text) >= sizeof first) goto bad;
    memcpy(first, text, (size_t)(x - text));
    first[x - text] = '\0';
    char *end;
    errno = 0;
    a = strtol(first, &end, 10);
    if (end == first || *end || errno) goto bad;
    b = strtol(x + 1, &end, 10);
    if (end == x + 1 || *end || errno) goto bad;
    if (a < 1 || b < 1 || a > 16384 || b > 16384) goto bad;
    *w = (int)a;
    *h = (int)b;
    return RB_OK;
bad:
    rb_error("bad --size '%s' (expected WxH, each from 1 to 16384)", text);
    return RB_ERR_INPUT;
}

int parse_amount(const char *text, const char *flag, long lo, long hi, size_t *out)
{
    long n;
    if (parse_count(text, flag, lo, hi, &n)) return RB_ERR_INPUT;
    *out = (size_t)n;
    return RB_OK;
}

int cli_run_job(rb_cl *cl, rb_cl_job *j, long repeat, double evaluations, rb_timing *t)
{
    if (!repeat) return rb_cl_job_run(cl, j, NULL);
    return rb_time_repeat(cl, j, (int)repeat, evaluations, t);
}

void cli_report_timing(const char *command, const char *what, const char *unit,
                       const rb_timing *t, const rb_cl *cl, const char *note)
{
    fprintf(stderr,
            "%s: %s: median %.3f ms over %d runs (interval %.3f to %.3f ms at %.1f %%; min %.3f, "
            "max %.3f) = %.2f ns a %s on %s%s\n",
            command, what, t->median_ms, t->runs, t->ci_low_ms, t->ci_high_ms, 100 * t->ci_level,
            t->min_ms, t->max_ms, t->median_ms * 1e6 / t->evaluations, unit, cl->device_name,
            note ? note : "");
}

int cli_add_filter(cli_filters *set, const char *command, const char *spec)
{
    if (set->nfilters == (int)RB_COUNT(set->filters))
        return usage_error(command, "too many filters at", spec);
    set->filters[set->nfilters++] = spec;
    return RB_OK;
}

int cli_add_sweep(cli_filters *set, const char *command, const char *name)
{
    if (set->nsweeps == (int)RB_COUNT(set->sweeps))
        return usage_error(command, "too many sweeps at", name);
    set->sweeps[set->nsweeps++] = name;
    return RB_OK;
}

/* The filters of --filter and --sweep, in the order given (all parsed before any work). */
int collect_filters(const cli_filters *a, rb_filter **list, int *count)
{
    int st;
    *list = malloc((a->nfilters ? a->nfilters : 1) * sizeof **list);
    *count = 0;
    if (!*list) return rb_no_memory("the filters");
    for (int i = 0; i < a->nfilters; i++)
        if ((st = rb_filter_parse(a->filters[i], &(*list)[(*count)++]))) return st;
    for (int i = 0; i < a->nsweeps; i++) {
        rb_filter *sweep;
        int n;
        if ((st = rb_sweep(a->sweeps[i], &sweep, &n))) return st;
        rb_filter *grown = realloc(*list, (*count + n) * sizeof **list);
        if (!grown) {
            free(sweep);
            return rb_no_memory("the sweep's filters");
        }
        *list = grown;
        memcpy(*list + *count, sweep, n * sizeof *sweep);
        *count += n;
        free(sweep);
    }
    return RB_OK;
}

int cli_reconstruction_inputs(const char *filter_spec, const char *volume_spec, rb_filter *filter,
                              int *exact, rb_volume *v)
{
    int st;
    *exact = strcmp(filter_spec, "exact") == 0;
    if ((!*exact && (st = rb_filter_parse(filter_spec, filter))) ||
        (st = rb_volume_parse(volume_spec, v)))
        return st;
    if (*exact && !rb_volume_has_truth(v)) {
        rb_error("--filter exact needs a volume with an analytic signal (ml or cube), not '%s'",
                 volume_spec);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int cli_session_begin(cli_session *s, const cli_filters *set, const char *device)
{
    memset(s, 0, sizeof *s);
    int st = rb_cl_device_index(device, &s->device);
    return st ? st : collect_filters(set, &s->filters, &s->count);
}

int cli_session_open(cli_session *s, const char *kernels, const char *output)
{
    int st = rb_cl_open(&s->cl, s->device, rb_cl_kernels_dir(kernels));
    return st ? st : rb_output_open(&s->out, output);
}

void cli_session_end(cli_session *s)
{
    if (s->out.fp) rb_output_abort(&s->out);
    rb_cl_close(&s->cl);
    free(s->filters);
}

int parse_sizes(const char *text, int *lo, int *hi, int *step)
{
    char buf[64], *h, *st;
    long v[3];
    if (strlen(text) >= sizeof buf || !(h = strchr(strcpy(buf, text), ':')) ||
        !(st = strchr(h + 1, ':'))) {
        rb_error("--sizes '%s': give LO:HI:STEP, e.g. 20:80:4", text);
        return RB_ERR_INPUT;
    }
    *h++ = *st++ = '\0';
    if (parse_count(buf, "--sizes LO", 4, 256, &v[0]) || parse_count(h, "--sizes HI", v[0], 256, &v[1]) ||
        parse_count(st, "--sizes STEP", 1, 256, &v[2]))
        return RB_ERR_INPUT;
    *lo = (int)v[0];
    *hi = (int)v[1];
    *step = (int)v[2];
    return RB_OK;
}

int cli_store_samples(const rb_storage *s, rb_volume *v, double *bits)
{
    char name[64];
    int st = rb_storage_apply(s, v->samples, v->n, rb_lattice_cosets(v->lattice_kind), bits);
    rb_storage_format(s, name, sizeof name);
    if (!st && s->kind != RB_STORE_F32)
        fprintf(stderr, "storage %s: %.4g bits a sample (f32: 32)\n", name, *bits);
    return st;
}

int cli_check_device_type(const rb_filter *f, const char *spec, int gradient, int stored)
{
    const char *why = stored ? rb_stored_refusal(f, gradient) : NULL;
    if (why) rb_error("--device-type stored with '%s': %s", spec, why);
    return why ? RB_ERR_INPUT : RB_OK;
}

int cli_device_type(rb_reconstruction *r, const rb_storage *s, int stored)
{
    if (!stored) return RB_OK; /* the storage is u8 or u16: cli_parse_options checked */
    return rb_reconstruction_set_stored(r, s->kind == RB_STORE_U8 ? 8 : 16);
}

int parse_edge(const char *text, const char *command, int *edge)
{
    if (strcmp(text, "zero") == 0) *edge = RB_EDGE_ZERO;
    else if (strcmp(text, "clamp") == 0) *edge = RB_EDGE_CLAMP;
    else return usage_error(command, "bad --edge (allowed: zero, clamp)", text);
    return RB_OK;
}

/* getopt_long values of the shared options: above every character, so never a subcommand's. */
enum {
    SHARED_DEVICE = 256,
    SHARED_KERNELS,
    SHARED_FILTER,
    SHARED_SWEEP,
    SHARED_ONE_FILTER,
    SHARED_VOLUME,
    SHARED_EDGE,
    SHARED_GRADIENT,
    SHARED_STORAGE,
    SHARED_DEVICE_TYPE,
    SHARED_REPEAT,
    SHARED_SEED,
    SHARED_SIZE,
    SHARED_BOX,
    SHARED_END
};

/* The shared options whose place the subcommand gives, and --help, into all; how many. */
static size_t offer_shared(const cli_places *p, struct option *all)
{
    const struct {
        const void *place;
        struct option option;
    } shared[] = {
        {p->device, {"device", required_argument, 0, SHARED_DEVICE}},
        {p->kernels, {"kernels", required_argument, 0, SHARED_KERNELS}},
        {p->filters, {"filter", required_argument, 0, SHARED_FILTER}},
        {p->filters, {"sweep", required_argument, 0, SHARED_SWEEP}},
        {p->filter, {"filter", required_argument, 0, SHARED_ONE_FILTER}},
        {p->volume, {"volume", required_argument, 0, SHARED_VOLUME}},
        {p->edge, {"edge", required_argument, 0, SHARED_EDGE}},
        {p->gradient, {"gradient", required_argument, 0, SHARED_GRADIENT}},
        {p->storage, {"storage", required_argument, 0, SHARED_STORAGE}},
        {p->device_type, {"device-type", required_argument, 0, SHARED_DEVICE_TYPE}},
        {p->repeat, {"repeat", required_argument, 0, SHARED_REPEAT}},
        {p->seed, {"seed", required_argument, 0, SHARED_SEED}},
        {p->image, {"size", required_argument, 0, SHARED_SIZE}},
        {p->box, {"box", required_argument, 0, SHARED_BOX}},
        {p, {"help", no_argument, 0, 'h'}},
    };
    size_t n = 0;
    for (size_t i = 0; i < RB_COUNT(shared); i++)
        if (shared[i].place) all[n++] = shared[i].option;
    return n;
}

/* Takes -o or a shared option (getopt_long value c) into its place. */
static int take_shared(int c, const char *arg, const char *command, const cli_places *p)
{
    long n;
    switch (c) {
    case 'o': *p->output = arg; return RB_OK;
    case SHARED_DEVICE: *p->device = arg; return RB_OK;
    case SHARED_KERNELS: *p->kernels = arg; return RB_OK;
    case SHARED_FILTER: return cli_add_filter(p->filters, command, arg);
    case SHARED_SWEEP: return cli_add_sweep(p->filters, command, arg);
    case SHARED_ONE_FILTER:
        if (*p->filter) return usage_error(command, "second --filter", arg);
        *p->filter = arg;
        return RB_OK;
    case SHARED_VOLUME: *p->volume = arg; return RB_OK;
    case SHARED_EDGE: return parse_edge(arg, command, p->edge);
    case SHARED_GRADIENT:
        for (int i = 0; rb_gradient_names[i]; i++)
            if (strcmp(rb_gradient_names[i], arg) == 0) return *p->gradient = i, RB_OK;
        return usage_error(command, "bad --gradient (allowed: exact, central, lattice)", arg);
    case SHARED_STORAGE: return rb_storage_parse(arg, p->storage);
    case SHARED_DEVICE_TYPE:
        if (strcmp(arg, "f32") == 0 || strcmp(arg, "stored") == 0)
            return *p->device_type = arg[0] == 's', RB_OK;
        return usage_error(command, "bad --device-type (allowed: f32, stored)", arg);
    case SHARED_REPEAT: return parse_count(arg, "--repeat", 1, 1000, p->repeat);
    case SHARED_SEED:
        if (parse_count(arg, "--seed", 0, 1L << 62, &n)) return RB_ERR_INPUT;
        *p->seed = (unsigned long long)n;
        return RB_OK;
    case SHARED_SIZE: return parse_size(arg, &p->image->width, &p->image->height);
    case SHARED_BOX: return parse_real(arg, "--box", 1e-3, 1, p->box);
    default: return RB_ERR_RUNTIME; /* offer_shared offers no other */
    }
}

/* The subcommand's own options, then the shared ones it takes, {0}-ended, into all. */
static int merge_options(const cli_command *command, const cli_places *p, struct option *all,
                         size_t size)
{
    size_t n = 0, most_shared = SHARED_END - SHARED_DEVICE + 1; /* and --help */
    while (command->options && command->options[n].name) n++;
    if (n + most_shared + 1 > size) {
        rb_error("%s has more options than the option core holds", command->name);
        return RB_ERR_RUNTIME;
    }
    if (n) memcpy(all, command->options, n * sizeof *all);
    n += offer_shared(p, all + n);
    all[n] = (struct option){0, 0, 0, 0};
    return RB_OK;
}

int cli_parse_options(int argc, char **argv, const cli_command *command, const cli_places *places,
                      void *args)
{
    struct option all[48];
    int c, st = merge_options(command, places, all, RB_COUNT(all));
    if (st) return st;
    opterr = 0; /* the messages are ours, one line each */
    optind = 1; /* a study runs many subcommands in one process */
    while ((c = getopt_long(argc, argv, ":o:h", all, NULL)) != -1) {
        if (c == 'h') {
            fputs(command->usage, stdout);
            return RB_HELP_SHOWN;
        }
        if (c == ':') return usage_error(command->name, "missing value after", argv[optind - 1]);
        if (c == '?') return usage_error(command->name, "unknown option", argv[optind - 1]);
        st = c == 'o' || c >= SHARED_DEVICE ? take_shared(c, optarg, command->name, places)
                                            : command->own(c, optarg, args);
        if (st) return st;
    }
    if (places->first_operand) *places->first_operand = optind;
    else if (optind < argc) return usage_error(command->name, "unexpected argument", argv[optind]);
    const rb_storage *s = places->storage;
    if (places->device_type && *places->device_type && s && s->kind != RB_STORE_U8 &&
        s->kind != RB_STORE_U16) {
        char name[64];
        rb_storage_format(s, name, sizeof name);
        rb_error("--device-type stored needs --storage u8 or u16 (integers the device reads), "
                 "not %s", name);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}
