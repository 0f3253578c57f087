/* The study's time plan (src/study/plan.c, issue 27): a time line's budget as it starts, the
 * seconds expected of the lines left, and the last run's seconds read back from run-lines.csv,
 * on plans whose numbers are worked out here by hand. */
#include "testutil.h"

#include "common.h"
#include "study/plan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Fixed lines (not time lines) of the given last-run seconds, then time lines of the weights. */
static rb_plan plan_of(rb_plan_job *jobs, const double *last, int fixed, const double *weight,
                       int timed, double budget)
{
    for (int i = 0; i < fixed + timed; i++) {
        int t = i >= fixed;
        jobs[i] = (rb_plan_job){t, t ? NAN : last[i], t ? weight[i - fixed] : NAN, NAN, 0};
    }
    return (rb_plan){jobs, fixed + timed, budget};
}

static void test_without_a_study_budget_a_line_keeps_its_own(void **state)
{
    (void)state;
    rb_plan_job jobs[4];
    rb_plan p = plan_of(jobs, (double[]){10, 20}, 2, (double[]){60, 40}, 2, 0);
    assert_true(rb_plan_share(&p, 2, 1000) == 60 && rb_plan_share(&p, 3, 1e6) == 40);
    assert_true(isnan(rb_plan_share(&p, 0, 0))); /* not a time line */
    int unknown;
    assert_true(rb_plan_left(&p, 0, 0, &unknown) == 130 && unknown == 0);
}

/* Budget 100 s: the fixed lines are expected to take 30, leaving 70 for weights 60 and 40 (100):
 * 42 and 28. A generous budget leaves each its own; a spent one, 1 s. */
static void test_time_lines_share_what_the_others_leave(void **state)
{
    (void)state;
    rb_plan_job jobs[4];
    rb_plan p = plan_of(jobs, (double[]){10, 20}, 2, (double[]){60, 40}, 2, 100);
    int unknown;
    tu_assert_close(rb_plan_left(&p, 0, 0, &unknown), 100, 1e-12, 1, "expected total");
    jobs[0].took = 10, jobs[1].took = 20;
    tu_assert_close(rb_plan_share(&p, 2, 30), 42, 1e-12, 1, "first share");
    jobs[2].took = 50; /* it ran over: the next gets what is left */
    tu_assert_close(rb_plan_share(&p, 3, 80), 20, 1e-12, 1, "second share");
    tu_assert_close(rb_plan_share(&p, 3, 120), 1, 0, 1, "spent budget");
    p.budget_s = 1000;
    tu_assert_close(rb_plan_share(&p, 3, 80), 40, 0, 1, "generous budget");
}

/* The first fixed line took twice its last run's seconds: the lines after it are expected to
 * as well (2 x 20), and the time line's share shrinks to fit. */
static void test_a_slower_run_scales_the_estimates(void **state)
{
    (void)state;
    rb_plan_job jobs[3];
    rb_plan p = plan_of(jobs, (double[]){10, 20}, 2, (double[]){100}, 1, 200);
    jobs[0].took = 20;
    int unknown;
    tu_assert_close(rb_plan_left(&p, 1, 20, &unknown), 40 + 100, 1e-12, 1, "left, slower run");
    tu_assert_close(rb_plan_share(&p, 2, 20 + 40), 100, 0, 1, "within the budget");
    p.budget_s = 150;
    tu_assert_close(rb_plan_left(&p, 1, 20, &unknown), 40 + 90, 1e-12, 1, "left, tight budget");
}

/* A line the last run did not record: the mean of this run's lines stands for it; before any
 * has run it is not estimated, and said so. */
static void test_unrecorded_lines(void **state)
{
    (void)state;
    rb_plan_job jobs[3];
    rb_plan p = plan_of(jobs, (double[]){NAN, NAN, 5}, 3, NULL, 0, 0);
    int unknown;
    tu_assert_close(rb_plan_left(&p, 0, 0, &unknown), 5, 0, 1, "nothing run yet");
    assert_int_equal(unknown, 2);
    jobs[0].took = 8; /* no record to scale by: the others as recorded, the unknown as 8 */
    tu_assert_close(rb_plan_left(&p, 1, 8, &unknown), 8 + 5, 1e-12, 1, "one run");
    assert_int_equal(unknown, 0);
}

static void test_written_budget_is_the_last_given(void **state)
{
    (void)state;
    char *a[] = {"time", "--budget-s", "5", "--runs", "9", "--budget-s=12.5"};
    char *b[] = {"time", "--target-ms", "500"};
    char *c[] = {"time", "--budget-s"};
    assert_true(rb_plan_written_budget(6, a) == 12.5);
    assert_true(isnan(rb_plan_written_budget(3, b)));
    assert_true(isnan(rb_plan_written_budget(2, c)));
}

/* run-lines.csv as bench writes it, quoted fields included: each row to the first job of its
 * text not yet given one, a repeated line to each in turn; rows of no job ignored. */
static void test_history_matches_lines_by_text(void **state)
{
    (void)state;
    char path[] = "/tmp/rb_test_planXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("line,wall_s\n"
          "metrics --sweep named,12.5\n"
          "\"quality --filter cubic:B=0,C=1 --size \"\"x\"\"\",3\n"
          "profile --filter tent,0.5\n"
          "profile --filter tent,0.75\n"
          "gone --filter tent,99\n", f);
    fclose(f);
    const char *texts[] = {"profile --filter tent", "quality --filter cubic:B=0,C=1 --size \"x\"",
                           "metrics --sweep named", "profile --filter tent", "time --job probe"};
    rb_plan_job jobs[5];
    rb_plan p = plan_of(jobs, (double[]){NAN, NAN, NAN, NAN, NAN}, 5, NULL, 0, 0);
    assert_int_equal(rb_plan_read_history(&p, texts, path), RB_OK);
    unlink(path);
    assert_true(jobs[0].last == 0.5 && jobs[1].last == 3 && jobs[2].last == 12.5 &&
                jobs[3].last == 0.75 && isnan(jobs[4].last));
    assert_int_equal(rb_plan_read_history(&p, texts, "/nonexistent/run-lines.csv"), RB_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_without_a_study_budget_a_line_keeps_its_own),
        cmocka_unit_test(test_time_lines_share_what_the_others_leave),
        cmocka_unit_test(test_a_slower_run_scales_the_estimates),
        cmocka_unit_test(test_unrecorded_lines),
        cmocka_unit_test(test_written_budget_is_the_last_given),
        cmocka_unit_test(test_history_matches_lines_by_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
