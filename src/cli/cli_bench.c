/* reconbench bench and merge (SPEC §8): run a study file into a results folder, with progress,
 * optionally one share of its jobs (--shard K/N, for a cluster's job array); join the shares. */
#include "device/cl.h"
#include "cli/cli.h"
#include "cli/commands.h"
#include "common.h"
#include "config.h"
#include "io/csv.h"
#include "study/plan.h"
#include "study/study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* The usage text: head, the tables a study joins (from the command table), tail. */
static const char usage_bench_head[] =
    "usage: reconbench bench STUDY -o DIR [--shard K/N] [--fresh] [--budget-s S]\n"
    "                        [--device N] [--kernels DIR]\n"
    "       reconbench merge DIR\n"
    "\n"
    "Runs every job of the study file (one reconbench command a line, # comments) into DIR:\n"
    "each CSV job's rows into DIR/jobs/, then joined in line order into DIR/";

static const char usage_bench_tail[] =
    ";\nrender jobs write their -o path inside DIR; DIR/run.csv holds the run's metadata,\n"
    "DIR/run-lines.csv each line's seconds. Progress on stderr (one updating line on a\n"
    "terminal): first the expected total, from the seconds of DIR/run-lines.csv (an earlier\n"
    "run's) and the time lines' budgets, then each job with the time elapsed and left.\n"
    "\n"
    "  --shard K/N   run only share K of N (1 <= K <= N): every timing job in share 1, so that\n"
    "                the timings of a study come from one host, the other jobs dealt out in turn\n"
    "                (the first to share 1, the next to 2, ...); leave the joining to\n"
    "                `reconbench merge DIR` once every share is done\n"
    "  --fresh       run every job; without it a job whose output is in DIR and whose record\n"
    "                (DIR/jobs/NNNN.done: the line, version, commit, device) matches is\n"
    "                skipped, so an interrupted study goes on where it stopped\n"
    "  --budget-s S  the study's wall-time budget: each time line that gives --budget-s gets\n"
    "                instead, as it starts, at most that and its part (by those budgets) of\n"
    "                what S leaves once the other lines still to run take what is expected\n"
    "A job that fails is recorded (DIR/jobs/NNNN.failed, with its message) and the study goes on;\n"
    "the tables then join every job that succeeded, DIR/jobs/ is kept for a rerun of the failed\n"
    "ones, and bench exits non-zero naming them.\n";

/* The usage text into buf: "metrics.csv,\ntable1.csv, ... and lattice.csv" between head and
 * tail, the first table ending the head's line. */
static void format_bench_usage(char *buf, size_t size)
{
    const char *tables[RB_STUDY_TABLES_MAX];
    int n = rb_study_tables(tables, RB_STUDY_TABLES_MAX);
    size_t used = (size_t)snprintf(buf, size, "%s", usage_bench_head);
    for (int i = 0; i < n && used < size; i++) {
        const char *separator = i == 0 ? "" : i == 1 ? ",\n" : i == n - 1 ? " and " : ", ";
        used += (size_t)snprintf(buf + used, size - used, "%s%s", separator, tables[i]);
    }
    if (used < size) snprintf(buf + used, size - used, "%s", usage_bench_tail);
}

typedef struct {
    const char *study, *output, *device, *kernels;
    int shard, shards, fresh;
    double budget_s; /* --budget-s, 0: none */
    char device_name[256], commit[128]; /* what a job's record names */
} bench_args;

static int parse_shard(const char *text, int *k, int *n)
{
    char extra;
    if (sscanf(text, "%d/%d%c", k, n, &extra) != 2 || *n < 1 || *k < 1 || *k > *n || *n > 100000) {
        rb_error("bad --shard '%s' (expected K/N with 1 <= K <= N)", text);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

/* bench's own option: the share of the jobs. */
static int take_bench_option(int c, const char *arg, void *args)
{
    bench_args *a = args;
    if (c == 's') return parse_shard(arg, &a->shard, &a->shards);
    if (c == 'f') a->fresh = 1;
    if (c == 'b') return parse_real(arg, "--budget-s", 1, 1e6, &a->budget_s);
    return RB_OK;
}

static int parse_bench_args(int argc, char **argv, bench_args *a)
{
    static const struct option own[] = {{"shard", required_argument, 0, 's'},
                                        {"fresh", no_argument, 0, 'f'},
                                        {"budget-s", required_argument, 0, 'b'}, {0, 0, 0, 0}};
    char usage[2048];
    format_bench_usage(usage, sizeof usage);
    const cli_command command = {"bench", usage, own, take_bench_option};
    int first;
    *a = (bench_args){.shard = 1, .shards = 1};
    const cli_places places = {.output = &a->output, .device = &a->device, .kernels = &a->kernels,
                               .first_operand = &first};
    int st = cli_parse_options(argc, argv, &command, &places, a);
    if (st) return st;
    if (first + 1 != argc)
        return usage_error("bench", "expected one study file, got", first < argc ? argv[argc - 1] : "none");
    a->study = argv[first];
    if (!a->output) return usage_error("bench", "missing option", "-o");
    return RB_OK;
}

/* The job's command line as run: its paths into DIR (paths[k] for rb_study_path_flags[k]; a
 * CSV job's -o DIR/jobs/NNNN-TABLE in paths[0]), a time line's --budget-s share (budget, or
 * NULL: none; after the line's own, so that it counts), the device flags passed on. */
static int job_argv(const bench_args *a, const rb_study_job *job, int index, char **argv,
                    char (*paths)[4400], char *series, char *budget)
{
    int n = 0;
    const char *table = rb_study_table(job->argc, (char **)job->argv);
    for (int i = 0; i < job->argc; i++) {
        argv[n++] = job->argv[i];
        for (size_t k = 0; k < RB_STUDY_PATH_FLAGS && i + 1 < job->argc; k++)
            if (strcmp(job->argv[i], rb_study_path_flags[k]) == 0) {
                snprintf(paths[k], sizeof paths[k], "%s/%s", a->output, job->argv[++i]);
                argv[n++] = paths[k];
                break;
            }
    }
    if (table) {
        snprintf(paths[0], sizeof paths[0], "%s/jobs/%04d-%s", a->output, index + 1, table);
        argv[n++] = "-o";
        argv[n++] = paths[0];
    }
    if (strcmp(job->argv[0], "time") == 0) { /* its rows' series: the line they came from */
        snprintf(series, 16, "%d", job->line);
        argv[n++] = "--series";
        argv[n++] = series;
    }
    if (budget) argv[n++] = "--budget-s", argv[n++] = budget;
    if (a->device) argv[n++] = "--device", argv[n++] = (char *)a->device;
    if (a->kernels) argv[n++] = "--kernels", argv[n++] = (char *)a->kernels;
    argv[n] = NULL;
    return n;
}

/* Job k of n starting: elapsed, and what the plan expects of it and the jobs after it. */
static void progress(int k, int n, const rb_study_job *job, double elapsed, const rb_plan *p)
{
    char left[64] = "?";
    int unknown;
    double seconds = rb_plan_left(p, k - 1, elapsed, &unknown);
    if (unknown < n - k + 1)
        snprintf(left, sizeof left, "%.0f s%s", seconds, unknown ? ", some lines not estimated" : "");
    if (isatty(2))
        fprintf(stderr, "\r\033[K[%d/%d] %.60s (%.0f s elapsed, about %s left)", k, n, job->text,
                elapsed, left);
    else
        fprintf(stderr, "bench [%d/%d] line %d: %s (%.0f s elapsed, about %s left)\n", k, n,
                job->line, job->text, elapsed, left);
}

static void iso_date(char *buf, size_t size)
{
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static void git_commit(char *buf, size_t size)
{
    char cmd[4300];
    snprintf(buf, size, "unknown");
    snprintf(cmd, sizeof cmd, "git -C '%s' rev-parse HEAD 2>/dev/null", RB_SOURCE_DIR);
    FILE *p = popen(cmd, "r");
    if (!p) return;
    if (fgets(buf, (int)size, p)) buf[strcspn(buf, "\n")] = '\0';
    else snprintf(buf, size, "unknown");
    pclose(p);
}

/* The host CPU's model name (/proc/cpuinfo's first "model name"), or "unknown". */
static void cpu_model(char *buf, size_t size)
{
    char *info = rb_read_file("/proc/cpuinfo"), *line = info;
    while (line && strncmp(line, "model name", 10) != 0)
        line = (line = strchr(line, '\n')) ? line + 1 : NULL;
    const char *value = line ? strchr(line, ':') : NULL;
    if (value) value += 1 + strspn(value + 1, " \t");
    snprintf(buf, size, "%.*s", value ? (int)strcspn(value, "\n") : 7, value ? value : "unknown");
    free(info);
}

/* DIR/run.csv (a share's: DIR/jobs/run-share-K.csv, which merge joins): what ran, where, when. */
static int write_run_csv(const bench_args *a, int jobs, double seconds)
{
    rb_cl cl;
    int index, st;
    if ((st = rb_cl_device_index(a->device, &index)) ||
        (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a->kernels))))
        return st;
    char path[4200], date[64], commit[128], index_text[16], count_text[16], wall[32], count[32];
    char cpu[256], budget[32] = "";
    if (a->shards == 1) snprintf(path, sizeof path, "%s/run.csv", a->output);
    else snprintf(path, sizeof path, "%s/jobs/run-share-%d.csv", a->output, a->shard);
    iso_date(date, sizeof date);
    git_commit(commit, sizeof commit);
    /* two numbers, not "K/N", which spreadsheets read as a date */
    snprintf(index_text, sizeof index_text, "%d", a->shard);
    snprintf(count_text, sizeof count_text, "%d", a->shards);
    snprintf(wall, sizeof wall, "%.1f", seconds);
    snprintf(count, sizeof count, "%d", jobs);
    cpu_model(cpu, sizeof cpu);
    if (a->budget_s > 0) snprintf(budget, sizeof budget, "%.0f", a->budget_s);
    const char *rows[][2] = {{"date", date}, {"git_commit", commit},
                             {"reconbench_version", RB_VERSION}, {"study", a->study},
                             {"shard_index", index_text}, {"shard_count", count_text},
                             {"jobs", count}, {"wall_s", wall}, {"budget_s", budget},
                             {"platform", cl.platform_name}, {"device", cl.device_name},
                             {"driver", cl.driver}, {"fp64", cl.fp64 ? "yes" : "no"},
                             {"cpu", cpu}};
    rb_output o;
    if ((st = rb_output_open(&o, path)) == RB_OK) {
        fputs("key,value\n", o.fp);
        for (size_t i = 0; i < RB_COUNT(rows); i++) {
            rb_csv_field(o.fp, rows[i][0]);
            fputc(',', o.fp);
            rb_csv_field(o.fp, rows[i][1]);
            fputc('\n', o.fp);
        }
        st = rb_output_commit(&o);
    }
    rb_cl_close(&cl);
    return st;
}

/* Whether job i is in this share: every timing job in share 1 (timings compare only on one
 * host), the other jobs dealt out in turn. */
static int in_share(const bench_args *a, const rb_study *s, int i)
{
    if (strcmp(s->jobs[i].argv[0], "time") == 0) return a->shard == 1;
    int dealt = 0;
    for (int k = 0; k < i; k++) dealt += strcmp(s->jobs[k].argv[0], "time") != 0;
    return dealt % a->shards == a->shard - 1;
}

/* DIR/jobs/NNNN.EXT of job index i. */
static void record_path(const bench_args *a, int i, const char *ext, char *buf, size_t size)
{
    snprintf(buf, size, "%s/jobs/%04d.%s", a->output, i + 1, ext);
}

/* What a finished job's record says: the line as written, version, commit, device. */
static void record_text(const bench_args *a, const rb_study_job *job, char *buf, size_t size)
{
    snprintf(buf, size, "line: %s\nversion: %s\ncommit: %s\ndevice: %s\n", job->text, RB_VERSION,
             a->commit, a->device_name);
}

/* Writes text (and the failure's message, if any), then the seconds the job took, as job i's
 * record with that extension. */
static void write_record(const bench_args *a, const rb_study_job *job, int i, const char *ext,
                         const char *message, double seconds)
{
    char path[4400], text[4800];
    rb_output o;
    record_path(a, i, ext, path, sizeof path);
    record_text(a, job, text, sizeof text);
    if (rb_output_open(&o, path)) return; /* the job's outcome stands; only the record is lost */
    fputs(text, o.fp);
    if (message) fprintf(o.fp, "error: %s\n", message);
    fprintf(o.fp, "wall_s: %.1f\n", seconds);
    rb_output_commit(&o);
}

/* Whether job i ran to the end before with the same record (its seconds aside) and its output
 * is still there. */
static int done_before(const bench_args *a, const rb_study_job *job, int i, const char *output)
{
    char path[4400], text[4800];
    record_path(a, i, "done", path, sizeof path);
    char *was = a->fresh ? NULL : rb_read_file(path);
    record_text(a, job, text, sizeof text);
    size_t n = strlen(text);
    int same = was && strncmp(was, text, n) == 0 &&
               (!was[n] || strncmp(was + n, "wall_s: ", 8) == 0) && output[0] &&
               access(output, F_OK) == 0;
    free(was);
    return same;
}

/* The plan of the share's jobs (their study indices into order): time lines and their own
 * budgets, the seconds of DIR/run-lines.csv; the expected total on stderr. */
static int make_plan(const bench_args *a, const rb_study *s, rb_plan *p, int *order)
{
    const char **texts = calloc((size_t)s->count, sizeof *texts);
    *p = (rb_plan){calloc((size_t)s->count, sizeof *p->jobs), 0, a->budget_s};
    if (!texts || !p->jobs) {
        free(texts);
        return rb_no_memory("the study's plan");
    }
    int timed = 0, unknown;
    for (int i = 0; i < s->count; i++) {
        if (!in_share(a, s, i)) continue;
        const rb_study_job *job = &s->jobs[i];
        rb_plan_job *j = &p->jobs[p->count];
        j->timed = strcmp(job->argv[0], "time") == 0;
        j->weight = j->timed ? rb_plan_written_budget(job->argc, job->argv) : NAN;
        j->last = j->took = NAN;
        timed += j->timed;
        texts[p->count] = job->text;
        order[p->count++] = i;
    }
    char history[4200];
    snprintf(history, sizeof history, "%s/run-lines.csv", a->output);
    int st = rb_plan_read_history(p, texts, history);
    free(texts);
    double total = rb_plan_left(p, 0, 0, &unknown);
    if (unknown == p->count) {
        fprintf(stderr, "bench: %d jobs, no estimate (none of their lines in %s, an earlier "
                "run's record, and no time line with --budget-s)\n", p->count, history);
        return st;
    }
    fprintf(stderr, "bench: %d jobs, expected about %.0f s (%.1f min", p->count, total, total / 60);
    if (a->budget_s > 0)
        fprintf(stderr, "; --budget-s %.0f: the %d time lines share what the other lines leave",
                a->budget_s, timed);
    if (unknown)
        fprintf(stderr, "; %d line%s not counted: not in %s, an earlier run's record, nor a time "
                "line with --budget-s", unknown, unknown == 1 ? "" : "s", history);
    fputs(")\n", stderr);
    return st;
}

/* Each job of the share in turn: skipped when done before, else run, a time line with its
 * share of the budget; a failure recorded and counted (*failed, the worst status into *worst),
 * the study going on. */
static int run_jobs(const bench_args *a, const rb_study *s, int *ran, int *failed)
{
    double t0 = rb_seconds();
    int timed = 0, worst = RB_OK, *order = calloc((size_t)s->count, sizeof *order);
    rb_plan plan = {0};
    *ran = *failed = 0;
    int st = order ? make_plan(a, s, &plan, order) : rb_no_memory("the study's plan");
    for (int k = 0; k < plan.count && !st; k++) {
        int i = order[k];
        const rb_study_job *job = &s->jobs[i];
        char *argv[RB_JOB_MAX_ARGS + 10], paths[RB_STUDY_PATH_FLAGS][4400] = {""}, path[4400];
        char series[16], budget[32];
        double share = rb_plan_share(&plan, k, rb_seconds() - t0);
        snprintf(budget, sizeof budget, "%.1f", share);
        int argc = job_argv(a, job, i, argv, paths, series, a->budget_s > 0 && !isnan(share) ? budget : NULL);
        progress(k + 1, plan.count, job, rb_seconds() - t0, &plan);
        if (done_before(a, job, i, paths[0])) {
            fprintf(stderr, "bench: line %d done before (same line, version, commit and device): "
                    "skipped\n", job->line);
            plan.jobs[k].took = 0, plan.jobs[k].skipped = 1;
            (*ran)++;
            continue;
        }
        if (a->budget_s > 0 && !isnan(share))
            fprintf(stderr, "bench: line %d gets --budget-s %s (its own %g s)\n", job->line, budget,
                    plan.jobs[k].weight);
        double start = rb_seconds();
        /* render -o names a file, or with --paper-figures a folder: make what it needs */
        int done = rb_make_folders(paths[0], strstr(job->text, "--paper-figures") != NULL);
        if (done == RB_OK) done = run_command(argc, argv);
        if (done == RB_HELP_SHOWN) done = RB_OK; /* a job line with --help: printed, nothing to join */
        plan.jobs[k].took = rb_seconds() - start;
        record_path(a, i, done ? "done" : "failed", path, sizeof path);
        unlink(path); /* the other outcome's record, from an earlier run */
        if (done) {
            if (isatty(2)) fputc('\n', stderr);
            write_record(a, job, i, "failed", rb_last_error(), plan.jobs[k].took);
            rb_error("study '%s' line %d failed (recorded; going on): %s", a->study, job->line,
                     job->text);
            (*failed)++;
            worst = worst == RB_ERR_RUNTIME ? worst : done;
            continue;
        }
        write_record(a, job, i, "done", NULL, plan.jobs[k].took);
        timed++;
        (*ran)++;
    }
    if (isatty(2)) fputc('\n', stderr);
    fprintf(stderr, "bench: %d job%s done (%d run now) in %.1f s\n", *ran, *ran == 1 ? "" : "s",
            timed, rb_seconds() - t0);
    free(plan.jobs);
    free(order);
    return st ? st : worst;
}

/* Names the failed jobs of the share in one line; their records are in DIR/jobs. */
static void report_failures(const bench_args *a, const rb_study *s, int failed)
{
    char lines[1024] = "";
    size_t used = 0;
    for (int i = 0; i < s->count && used < sizeof lines; i++) {
        char path[4400];
        record_path(a, i, "failed", path, sizeof path);
        if (in_share(a, s, i) && access(path, F_OK) == 0)
            used += (size_t)snprintf(lines + used, sizeof lines - used, "%s%d", used ? ", " : "",
                                     s->jobs[i].line);
    }
    rb_error("%d job%s of study '%s' failed, on line%s %s (messages in %s/jobs/NNNN.failed; "
             "run it again to retry them)", failed, failed == 1 ? "" : "s", a->study,
             failed == 1 ? "" : "s", lines, a->output);
}

/* What each job's record names: the device (opened once, closed) and the commit. */
static int identify(bench_args *a)
{
    rb_cl cl;
    int index, st;
    if ((st = rb_cl_device_index(a->device, &index)) ||
        (st = rb_cl_open(&cl, index, rb_cl_kernels_dir(a->kernels))))
        return st;
    snprintf(a->device_name, sizeof a->device_name, "%s", cl.device_name);
    rb_cl_close(&cl);
    git_commit(a->commit, sizeof a->commit);
    return RB_OK;
}

int cmd_bench(int argc, char **argv)
{
    bench_args a;
    rb_study s;
    int st = parse_bench_args(argc, argv, &a), ran;
    if (st) return st;
    if ((st = rb_study_read(a.study, &s))) {
        rb_study_free(&s);
        return st;
    }
    char jobs_dir[4200];
    snprintf(jobs_dir, sizeof jobs_dir, "%s/jobs", a.output);
    double t0 = rb_seconds();
    int failed = 0, worst = RB_OK;
    if ((st = identify(&a)) == RB_OK && (st = rb_make_folders(jobs_dir, 1)) == RB_OK) {
        worst = run_jobs(&a, &s, &ran, &failed);
        /* a whole study joins what succeeded; its job files stay while any failed */
        if (a.shards == 1) st = rb_study_merge(a.output, failed > 0);
        if (st == RB_OK) st = write_run_csv(&a, ran, rb_seconds() - t0);
        if (failed) report_failures(&a, &s, failed);
    }
    rb_study_free(&s);
    return st ? st : worst;
}

int cmd_merge(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        char usage[2048];
        format_bench_usage(usage, sizeof usage);
        fputs(usage, stdout);
        return RB_HELP_SHOWN;
    }
    if (argc != 2) return usage_error("merge", "expected one results folder, got", argc > 2 ? argv[2] : "none");
    return rb_study_merge(argv[1], 0);
}
