#include "study/study.h"

#include "cli/commands.h"
#include "common.h"
#include "io/columns.h"
#include "io/csv.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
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

const char *const rb_study_path_flags[RB_STUDY_PATH_FLAGS] = {"-o", "--images"};

/* The path flag that word spells otherwise than "FLAG PATH", as getopt would also read it
 * (-oPATH, --images=PATH, --ima PATH, ...), or NULL: bench could not keep that path in DIR. */
static const char *path_flag_respelled(const char *word)
{
    size_t name = strcspn(word, "="); /* a long option's name, before any =VALUE */
    for (int k = 0; k < RB_STUDY_PATH_FLAGS; k++) {
        const char *flag = rb_study_path_flags[k];
        if (strcmp(word, flag) == 0) continue;
        if (flag[1] != '-' && strncmp(word, flag, 2) == 0) return flag;
        if (flag[1] == '-' && name > 2 && strncmp(word, flag, name) == 0) return flag;
    }
    return NULL;
}

static int is_path_flag(const char *word)
{
    for (int k = 0; k < RB_STUDY_PATH_FLAGS; k++)
        if (strcmp(word, rb_study_path_flags[k]) == 0) return 1;
    return 0;
}

/* Whether path stays inside the results folder: relative, and no ".." component. */
static int path_inside(const char *path)
{
    if (path[0] == '/') return 0;
    for (const char *c = path; *c;) {
        size_t n = strcspn(c, "/");
        if (n == 2 && strncmp(c, "..", 2) == 0) return 0;
        c += n + (c[n] == '/');
    }
    return 1;
}

/* Every path a job writes is inside the results folder, and spelled so that bench finds it. */
static int check_paths(const rb_study_job *job, const char *path)
{
    for (int i = 1; i < job->argc; i++) {
        const char *w = job->argv[i], *respelled = path_flag_respelled(w);
        if (respelled) {
            rb_error("study '%s' line %d: '%s': write '%s PATH', two words, the flag in full (a "
                     "job's outputs stay inside the results folder)", path, job->line, w,
                     respelled);
            return RB_ERR_INPUT;
        }
        if (!is_path_flag(w) || i + 1 == job->argc) continue;
        if (!path_inside(job->argv[++i])) {
            rb_error("study '%s' line %d: %s '%s' leaves the results folder (allowed: a path "
                     "relative to it with no '..' component)", path, job->line, w, job->argv[i]);
            return RB_ERR_INPUT;
        }
    }
    return RB_OK;
}

/* Splits one line into words (specs hold no spaces); checks the command, -o and the paths. */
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
    if (check_paths(job, path)) return RB_ERR_INPUT;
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

/* The rows (after the header) of a share's run record, DIR/jobs/run-share-K.csv, or NULL. */
static char *share_record(const char *dir, int k)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jobs/run-share-%d.csv", dir, k);
    char *text = rb_read_file(path), *body = text ? strchr(text, '\n') : NULL;
    if (!body) {
        free(text);
        return NULL;
    }
    memmove(text, body + 1, strlen(body + 1) + 1);
    return text;
}

/* How many jobs of DIR/jobs failed (their .failed records). */
static int failed_records(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jobs", dir);
    DIR *d = opendir(path);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        n += len > 7 && strcmp(e->d_name + len - 7, ".failed") == 0;
    }
    if (d) closedir(d);
    return n;
}

/* The line after line, or its end. */
static const char *next_line(const char *line)
{
    line += strcspn(line, "\n");
    return *line ? line + 1 : line;
}

/* The value text of key in a record's rows (as written, quoted if it was), or "". */
static void record_value(const char *rows, const char *key, char *buf, size_t size)
{
    size_t len = strlen(key);
    buf[0] = '\0';
    for (const char *line = rows; *line; line = next_line(line))
        if (strncmp(line, key, len) == 0 && line[len] == ',') {
            size_t n = strcspn(line + len + 1, "\n");
            snprintf(buf, size, "%.*s", (int)(n < size ? n : size - 1), line + len + 1);
            return;
        }
}

/* The shares' run records joined: DIR/run-shares.csv keeps each one (shard_index,key,value
 * rows), DIR/run.csv describes the whole study — share 1's rows (its host ran every timing)
 * with shard_index "all", jobs summed, wall_s the longest share's, date the latest. */
static int merge_run_records(const char *dir)
{
    char *rows[1024] = {0};
    int n = 0, st = RB_OK;
    while (n < 1024 && (rows[n] = share_record(dir, n + 1))) n++;
    if (!n) return RB_OK;
    char path[4200], value[256], latest[256] = "";
    long jobs = 0;
    double wall = 0;
    rb_output all, whole;
    snprintf(path, sizeof path, "%s/run-shares.csv", dir);
    if ((st = rb_output_open(&all, path))) goto done;
    fputs("shard_index,key,value\n", all.fp);
    for (int k = 0; k < n; k++) {
        for (const char *line = rows[k]; *line; line = next_line(line))
            fprintf(all.fp, "%d,%.*s\n", k + 1, (int)strcspn(line, "\n"), line);
        record_value(rows[k], "jobs", value, sizeof value);
        jobs += atol(value);
        record_value(rows[k], "wall_s", value, sizeof value);
        wall = fmax(wall, atof(value));
        record_value(rows[k], "date", value, sizeof value);
        if (strcmp(value, latest) > 0) snprintf(latest, sizeof latest, "%s", value);
    }
    if ((st = rb_output_commit(&all))) goto done;
    snprintf(path, sizeof path, "%s/run.csv", dir);
    if ((st = rb_output_open(&whole, path))) goto done;
    fputs("key,value\n", whole.fp);
    for (const char *line = rows[0]; *line; line = next_line(line)) {
        if (!strncmp(line, "shard_index,", 12)) fputs("shard_index,all\n", whole.fp);
        else if (!strncmp(line, "jobs,", 5)) fprintf(whole.fp, "jobs,%ld\n", jobs);
        else if (!strncmp(line, "wall_s,", 7)) fprintf(whole.fp, "wall_s,%.1f\n", wall);
        else if (!strncmp(line, "date,", 5)) fprintf(whole.fp, "date,%s\n", latest);
        else fprintf(whole.fp, "%.*s\n", (int)strcspn(line, "\n"), line);
    }
    st = rb_output_commit(&whole);
done:
    for (int k = 0; k < n; k++) free(rows[k]);
    return st;
}

/* The names in DIR/jobs that end in ext, sorted (NNNN- prefixes: job order); how many into *n. */
static char **job_files(const char *dir, const char *ext, int *n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jobs", dir);
    DIR *d = opendir(path);
    char **names = NULL;
    int cap = 0;
    size_t len = strlen(ext);
    *n = 0;
    for (struct dirent *e; d && (e = readdir(d));) {
        size_t l = strlen(e->d_name);
        if (l <= len || strcmp(e->d_name + l - len, ext) != 0) continue;
        if (*n == cap) {
            char **grown = realloc(names, (cap = cap ? 2 * cap : 64) * sizeof *names);
            if (!grown) break;
            names = grown;
        }
        if (!(names[*n] = strdup(e->d_name))) break;
        (*n)++;
    }
    if (d) closedir(d);
    if (names) qsort(names, (size_t)*n, sizeof *names, by_name);
    return names;
}

/* DIR/run-lines.csv from the jobs' .done records (every share's): each line as written and
 * the seconds it took, in job order; records without seconds (older ones) left out. */
static int merge_run_lines(const char *dir)
{
    int n, st = RB_OK;
    char **names = job_files(dir, ".done", &n), path[4400];
    rb_output o;
    snprintf(path, sizeof path, "%s/run-lines.csv", dir);
    if (!n || (st = rb_output_open(&o, path))) goto done;
    rb_columns_write_header(o.fp, RB_TABLE_RUN_LINES);
    for (int i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/jobs/%s", dir, names[i]);
        char *record = rb_read_file(path), *wall = record ? strstr(record, "\nwall_s: ") : NULL;
        if (wall && strncmp(record, "line: ", 6) == 0) {
            char *line = record + 6;
            line[strcspn(line, "\n")] = '\0';
            rb_csv_field(o.fp, line);
            fputc(',', o.fp);
            rb_csv_number(o.fp, atof(wall + 9));
            fputc('\n', o.fp);
        }
        free(record);
    }
    st = rb_output_commit(&o);
done:
    for (int i = 0; i < n; i++) free(names[i]);
    free(names);
    return st;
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
        int record = (len >= 5 && strcmp(e->d_name + len - 5, ".done") == 0) ||
                     strncmp(e->d_name, "run-share-", 10) == 0;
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
    if (!keep && (keep = failed_records(dir)))
        fprintf(stderr, "merge: %d job%s failed (%s/jobs/NNNN.failed): the job files stay for a "
                "rerun of %s\n", keep, keep == 1 ? "" : "s", dir, keep == 1 ? "it" : "them");
    const char *tables[RB_STUDY_TABLES_MAX];
    int ntables = rb_study_tables(tables, RB_STUDY_TABLES_MAX);
    for (int t = 0; t < ntables && !st; t++) st = merge_table(dir, tables[t], names, n);
    if (!st) st = merge_run_records(dir);
    if (!st) st = merge_run_lines(dir);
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
