/* The study's time plan (issue 27): what each job of a share is expected to take, from the
 * seconds its line took in the last run (DIR/run-lines.csv) and the budgets of the time lines,
 * and the budget each time line gets as it starts, so that a study given a wall-time budget
 * (bench --budget-s) keeps it: the time lines share what the other lines leave. */
#ifndef RB_PLAN_H
#define RB_PLAN_H

typedef struct {
    int timed;     /* a time line: its rounds end when its budget is spent */
    double last;   /* seconds its line took in the last run, NAN if not recorded */
    double weight; /* a time line's own --budget-s, NAN where it gives none */
    double took;   /* seconds it took now, NAN until it has run */
    int skipped;   /* done before, not run now (took 0) */
} rb_plan_job;

typedef struct {
    rb_plan_job *jobs;
    int count;
    double budget_s; /* the study's wall-time budget, 0 for none */
} rb_plan;

/* A time line's own --budget-s (the last given), NAN if none. */
double rb_plan_written_budget(int argc, char *const *argv);

/* Fills each job's `last` from DIR/run-lines.csv (path): a row whose line is texts[k] gives
 * job k its seconds, each row one job, in order. No file: nothing known, RB_OK. */
int rb_plan_read_history(rb_plan *p, const char *const *texts, const char *path);

/* The --budget-s time line k gets when it starts at `elapsed` seconds into the study: without a
 * study budget, its own; with one, its weight's part of what the budget leaves once the lines
 * from k on that are not weighed take what is expected of them, at most its weight and at
 * least 1 s. NAN for a line that gives no --budget-s (it runs by its own rules). */
double rb_plan_share(const rb_plan *p, int k, double elapsed);

/* Seconds expected of jobs k to the end, k starting now at `elapsed`: a line that ran, what it
 * took; another, its last run's seconds scaled by how this run's lines compare with theirs so
 * far (or the mean of this run's, where it has no record); a weighed time line its share.
 * *unknown: how many have no estimate (not counted). */
double rb_plan_left(const rb_plan *p, int k, double elapsed, int *unknown);

#endif
