#include "study/plan.h"

#include "common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double rb_plan_written_budget(int argc, char *const *argv)
{
    double v = NAN;
    for (int i = 1; i < argc; i++) {
        const char *text = NULL;
        if (strcmp(argv[i], "--budget-s") == 0 && i + 1 < argc) text = argv[++i];
        else if (strncmp(argv[i], "--budget-s=", 11) == 0) text = argv[i] + 11;
        char *end;
        double x = text ? strtod(text, &end) : NAN;
        if (text && end != text && !*end && x > 0) v = x;
    }
    return v;
}

/* One CSV field at *s (quoted or not) into buf; *s moves past it and its comma. */
static void next_field(const char **s, char *buf, size_t size)
{
    const char *c = *s;
    size_t n = 0;
    if (*c == '"') {
        for (c++; *c && !(*c == '"' && c[1] != '"'); c++) {
            if (*c == '"') c++; /* a doubled quote stands for one */
            if (n + 1 < size) buf[n++] = *c;
        }
        if (*c == '"') c++;
    } else {
        for (; *c && *c != ',' && *c != '\n' && *c != '\r'; c++)
            if (n + 1 < size) buf[n++] = *c;
    }
    buf[n] = '\0';
    if (*c == ',') c++;
    *s = c;
}

int rb_plan_read_history(rb_plan *p, const char *const *texts, const char *path)
{
    char *all = rb_read_file(path), text[4096], number[64];
    if (!all) return RB_OK;
    if (strncmp(all, "line,wall_s\n", 12) != 0) { /* not the record bench writes */
        free(all);
        return RB_OK;
    }
    for (const char *c = strchr(all, '\n'); c && c[1]; c = strchr(c, '\n')) {
        c++;
        next_field(&c, text, sizeof text);
        next_field(&c, number, sizeof number);
        char *end;
        double seconds = strtod(number, &end);
        if (end == number || !(seconds >= 0)) continue;
        for (int k = 0; k < p->count; k++)
            if (isnan(p->jobs[k].last) && strcmp(texts[k], text) == 0) {
                p->jobs[k].last = seconds;
                break;
            }
    }
    free(all);
    return RB_OK;
}

/* How this run's finished lines (not the time lines, whose budgets set their pace) compare with
 * their last run: the ratio of the sums (1 with none to compare), and their mean seconds (NAN
 * with none). */
static void pace(const rb_plan *p, double *scale, double *mean)
{
    double now = 0, then = 0, sum = 0;
    int n = 0;
    for (int i = 0; i < p->count; i++) {
        const rb_plan_job *j = &p->jobs[i];
        if (j->timed || isnan(j->took) || j->skipped) continue;
        sum += j->took;
        n++;
        if (!isnan(j->last)) now += j->took, then += j->last;
    }
    *scale = then > 0 ? now / then : 1;
    *mean = n ? sum / n : NAN;
}

static int weighed(const rb_plan_job *j) { return j->timed && !isnan(j->weight); }

/* What a line that is not weighed is expected to take. */
static double expected(const rb_plan_job *j, double scale, double mean)
{
    if (!isnan(j->took)) return j->took;
    return !isnan(j->last) ? j->last * scale : mean;
}

/* The share of weighed time line j when the jobs from k on (none of them run yet) are still to
 * come, at `elapsed`. */
static double share_from(const rb_plan *p, int k, int j, double elapsed)
{
    const rb_plan_job *t = &p->jobs[j];
    if (!weighed(t)) return NAN;
    if (p->budget_s <= 0) return t->weight;
    double scale, mean, left = p->budget_s - elapsed, weights = 0;
    pace(p, &scale, &mean);
    for (int i = k; i < p->count; i++) {
        const rb_plan_job *o = &p->jobs[i];
        double e = weighed(o) ? NAN : expected(o, scale, mean);
        if (weighed(o)) weights += o->weight;
        else if (!isnan(e)) left -= e;
    }
    return fmin(t->weight, fmax(1, left * t->weight / weights));
}

double rb_plan_share(const rb_plan *p, int k, double elapsed)
{
    return share_from(p, k, k, elapsed);
}

double rb_plan_left(const rb_plan *p, int k, double elapsed, int *unknown)
{
    double scale, mean, sum = 0;
    pace(p, &scale, &mean);
    *unknown = 0;
    for (int i = k; i < p->count; i++) {
        const rb_plan_job *o = &p->jobs[i];
        double e = weighed(o) ? share_from(p, k, i, elapsed) : expected(o, scale, mean);
        if (isnan(e)) (*unknown)++;
        else sum += e;
    }
    return sum;
}
