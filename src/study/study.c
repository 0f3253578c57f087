#include "study/study.h"

#include "cli/commands.h"
#include "common.h"
#include "io/csv.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The command table without its functions (commands.h): this file is in the core library,
 * which is linked without the subcommands. */
#define NOT_RUN_HERE(function) NULL
static const rb_command commands[] = {RB_COMMAND_ROWS(NOT_RUN_HERE)};

static int has_word(int argc, char **argv, const char *word)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], word) == 0) return 1;
    return 0;
}

/* The command a study line may run by that name, or NULL. */
static const rb_command *study_command(const char *name)
{
    for (size_t i = 0; i < RB_COUNT(commands); i++)
        if (commands[i].in_study && strcmp(commands[i].name, name) == 0) return &commands[i];
    return NULL;
}

const char *rb_study_table(int argc, char **argv)
{
    const rb_command *c = study_command(argv[0]);
    if (!c) return NULL;
    if (c->csv_by_flag.flag && has_word(argc, argv, c->csv_by_flag.flag)) return c->csv_by_flag.csv;
    return c->csv;
}

int rb_study_tables(const char **tables, int most)
{
    int n = 0;
    for (size_t i = 0; i < RB_COUNT(commands); i++) {
        if (commands[i].csv && n < most) tables[n++] = commands[i].csv;
        if (commands[i].csv_by_flag.csv && n < most) tables[n++] = commands[i].csv_by_flag.csv;
    }
    return n;
}

/* The commands a study may run, for messages: the CSV jobs first, then the image jobs. */
static void known_commands(char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int images = 0; images < 2; images++)
        for (size_t i = 0; i < RB_COUNT(commands) && used < size; i++)
            if (commands[i].in_study && (commands[i].csv == NULL) == images)
                used += (size_t)snprintf(buf + used, size - used, "%s%s", used ? ", " : "",
                                         commands[i].name);
}

/* Splits one line into words (specs hold no spaces); checks the command and -o. */
static int parse_job(char *line, int lineno, const char *path, rb_study_job *job)
{
    job->line = lineno;
    job->argc = 0;
    for (char *w = strtok(line, " \t\r"); w; w = strtok(NULL, " \t\r")) {
        if (job->argc == RB_JOB_MAX_ARGS - 1) {
            rb_error("study '%s' line %d: more than %d words", path, lineno, RB_JOB_MAX_ARGS - 1);
            return RB_ERR_INPUT;
        }
        job->argv[job->argc++] = w;
    }
    job->argv[job->argc] = NULL;
    if (!study_command(job->argv[0])) {
        char allowed[128];
        known_commands(allowed, sizeof allowed);
        rb_error("study '%s' line %d: unknown job '%s' (allowed: %s)", path, lineno,
                 job->argv[0], allowed);
        return RB_ERR_INPUT;
    }
    int has_o = has_word(job->argc, job->argv, "-o");
    if (has_o == (rb_study_table(job->argc, job->argv) != NULL)) {
        rb_error("study '%s' line %d: %s", path, lineno,
                 has_o ? "CSV jobs write into the results folder: drop -o"
                       : "render jobs need -o images/NAME.png (relative to the results folder)");
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int rb_study_read(const char *path, rb_study *s)
{
    memset(s, 0, sizeof *s);
    char *text = rb_read_file(path);
    if (!text) {
        rb_error("cannot read study file '%s': %s", path, strerror(errno));
        return RB_ERR_INPUT;
    }
    size_t lines = 1;
    for (char *c = text; *c; c++) lines += *c == '\n';
    /* each job keeps its own copy of the line text, then its words */
    s->storage = text;
    s->jobs = calloc(lines, sizeof *s->jobs);
    if (!s->jobs) return rb_no_memory("the study's jobs");
    int lineno = 0;
    for (char *line = text, *next; line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        lineno++;
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        if (strspn(line, " \t\r") == strlen(line)) continue;
        rb_study_job *job = &s->jobs[s->count];
        if (!(job->text = strdup(line))) return rb_no_memory("the study's lines");
        int st = parse_job(line, lineno, path, job);
        if (st) {
            free(job->text); /* not counted yet, so rb_study_free would miss it */
            job->text = NULL;
            return st;
        }
        s->count++;
    }
    if (s->count == 0) {
        rb_error("study file '%s' has no jobs", path);
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

void rb_study_free(rb_study *s)
{
    for (int i = 0; i < s->count; i++) free(s->jobs[i].text);
    free(s->jobs);
    free(s->storage);
    memset(s, 0, sizeof *s);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Appends one job file: its header only when it is the first. */
static int append_file(FILE *out, const char *path, int *header_written)
{
    FILE *in = fopen(path, "r");
    if (!in) {
        rb_error("cannot read '%s': %s", path, strerror(errno));
        return RB_ERR_RUNTIME;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    for (int first = 1; (len = getline(&line, &cap, in)) >= 0; first = 0)
        if (!first || !*header_written) fwrite(line, 1, (size_t)len, out);
    *header_written = 1;
    free(line);
    fclose(in);
    return RB_OK;
}

static int merge_table(const char *dir, const char *table, char **names, int n)
{
    char path[4200];
    rb_output out;
    int st, header = 0, found = 0;
    for (int i = 0; i < n; i++) found += strstr(names[i], table) != NULL;
    if (!found) return RB_OK;
    snprintf(path, sizeof path, "%s/%s", dir, table);
    if ((st = rb_output_open(&out, path))) return st;
    for (int i = 0; i < n && !st; i++) {
        const char *dash = strchr(names[i], '-');
        if (!dash || strcmp(dash + 1, table) != 0) continue;
        snprintf(path, sizeof path, "%s/jobs/%s", dir, names[i]);
        st = append_file(out.fp, path, &header);
    }
    if (st) {
        rb_output_abort(&out);
        return st;
    }
    return rb_output_commit(&out);
}

/* DIR/jobs's .done records (bench's: a job that ran to the end) and the temporaries of jobs
 * an interruption stopped, then the folder, which a .failed record keeps. */
static int remove_records(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jobs", dir);
    DIR *d = opendir(path);
    if (!d) return RB_OK;
    for (struct dirent *e; (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        int record = len >= 5 && strcmp(e->d_name + len - 5, ".done") == 0;
        if (!record && !strstr(e->d_name, ".tmp.")) continue;
        snprintf(path, sizeof path, "%s/jobs/%s", dir, e->d_name);
        unlink(path);
    }
    closedir(d);
    snprintf(path, sizeof path, "%s/jobs", dir);
    rmdir(path);
    return RB_OK;
}

int rb_study_merge(const char *dir, int keep)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jobs", dir);
    DIR *d = opendir(path);
    if (!d) {
        rb_error("no job outputs to merge in '%s': %s", path, strerror(errno));
        return RB_ERR_INPUT;
    }
    char **names = NULL;
    int n = 0, cap = 0, st = RB_OK;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.' || !strstr(e->d_name, ".csv") || strstr(e->d_name, ".tmp.")) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **grown = realloc(names, cap * sizeof *names);
            if (!grown) { st = rb_no_memory("the job outputs' names"); break; }
            names = grown;
        }
        if (!(names[n] = strdup(e->d_name))) { st = rb_no_memory("the job outputs' names"); break; }
        n++;
    }
    closedir(d);
    if (names) qsort(names, (size_t)n, sizeof *names, by_name); /* NNNN- prefixes: job order */
    const char *tables[RB_STUDY_TABLES_MAX];
    int ntables = rb_study_tables(tables, RB_STUDY_TABLES_MAX);
    for (int t = 0; t < ntables && !st; t++) st = merge_table(dir, tables[t], names, n);
    for (int i = 0; i < n; i++) {
        if (st == RB_OK && !keep) {
            snprintf(path, sizeof path, "%s/jobs/%s", dir, names[i]);
            unlink(path);
        }
        free(names[i]);
    }
    free(names);
    if (st == RB_OK && !keep) st = remove_records(dir);
    return st;
}
