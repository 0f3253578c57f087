#define _POSIX_C_SOURCE 200809L
#include "study/baseline.h"

#include "common.h"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The child: its stdin from `in`, its stdout to `out`, through the shell. */
static void exec_child(const char *command, int in[2], int out[2])
{
    dup2(in[0], 0);
    dup2(out[1], 1);
    close(in[0]), close(in[1]), close(out[0]), close(out[1]);
    signal(SIGPIPE, SIG_DFL); /* ours is ignored; the child's own stays the default */
    execl("/bin/sh", "sh", "-c", command, (char *)NULL);
    _exit(127);
}

/* The baseline's next line, without its newline; "" at end of output. */
static int read_line(rb_baseline *b, char *line, size_t size)
{
    if (!fgets(line, (int)size, b->from)) {
        rb_error("baseline '%s' stopped answering", b->command);
        return RB_ERR_RUNTIME;
    }
    line[strcspn(line, "\n")] = '\0';
    if (strncmp(line, "error ", 6) == 0) {
        rb_error("baseline '%s': %s", b->command, line + 6);
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

static int unexpected(const rb_baseline *b, const char *line, const char *wanted)
{
    rb_error("baseline '%s' answered '%s' (expected %s)", b->command, line, wanted);
    return RB_ERR_RUNTIME;
}

int rb_baseline_start(rb_baseline *b, const char *command)
{
    int in[2] = {-1, -1}, out[2] = {-1, -1};
    char line[1024];
    memset(b, 0, sizeof *b);
    b->command = command;
    /* our ends close on exec: a baseline started later must not hold this one's input open */
    if (pipe(in) || pipe(out) || fcntl(in[1], F_SETFD, FD_CLOEXEC) ||
        fcntl(out[0], F_SETFD, FD_CLOEXEC)) {
        for (int i = 0; i < 2; i++) {
            if (in[i] >= 0) close(in[i]);
            if (out[i] >= 0) close(out[i]);
        }
        rb_error("baseline '%s': no pipe", command);
        return RB_ERR_RUNTIME;
    }
    signal(SIGPIPE, SIG_IGN); /* a baseline that dies is an error, not our end */
    /* set here, not in the child: between fork and exec only async-signal-safe calls */
    setenv("OMP_WAIT_POLICY", "passive", 1);
    fflush(NULL);
    if ((b->pid = fork()) == 0) exec_child(command, in, out);
    close(in[0]), close(out[1]);
    b->to = fdopen(in[1], "w"), b->from = fdopen(out[0], "r");
    if (b->pid < 0 || !b->to || !b->from) {
        rb_error("baseline '%s' could not start", command);
        return RB_ERR_RUNTIME;
    }
    int st = read_line(b, line, sizeof line);
    if (st) return st;
    if (strncmp(line, "implementations ", 16) != 0)
        return unexpected(b, line, "'implementations NAME...'");
    for (char *w = strtok(line + 16, " "); w; w = strtok(NULL, " ")) {
        if (b->count == RB_BASELINE_MAX_IMPLEMENTATIONS || strlen(w) >= sizeof b->names[0])
            return unexpected(b, w, "at most 4 names of under 64 characters");
        strcpy(b->names[b->count++], w);
    }
    return b->count ? RB_OK : unexpected(b, line, "at least one implementation");
}

int rb_baseline_prepare(rb_baseline *b, int impl, const char *job, const char *spec,
                        size_t points, int *id)
{
    char line[1024];
    fprintf(b->to, "prepare %s %s %s %zu\n", b->names[impl], job, spec, points);
    fflush(b->to);
    int st = read_line(b, line, sizeof line);
    if (st) return st;
    *id = -1;
    if (strncmp(line, "declined ", 9) == 0) {
        fprintf(stderr, "time: %s declines %s %s: %s\n", b->names[impl], job, spec, line + 9);
        return RB_OK;
    }
    if (sscanf(line, "ready %d", id) != 1 || *id < 0) return unexpected(b, line, "'ready ID'");
    return RB_OK;
}

int rb_baseline_run(rb_baseline *b, int id, double *ms)
{
    char line[1024];
    fprintf(b->to, "run %d\n", id);
    fflush(b->to);
    int st = read_line(b, line, sizeof line);
    if (st) return st;
    if (sscanf(line, "ms %lf", ms) != 1 || !(*ms > 0)) return unexpected(b, line, "'ms MS'");
    return RB_OK;
}

void rb_baseline_stop(rb_baseline *b)
{
    if (b->to) fclose(b->to);
    if (b->from) fclose(b->from);
    if (b->pid > 0) waitpid(b->pid, NULL, 0);
    memset(b, 0, sizeof *b);
}
