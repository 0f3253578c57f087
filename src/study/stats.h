/* Statistics of repeated measurements (issue 15): the median with a distribution-free
 * confidence interval, from order statistics, so that noisy timings are reported with their
 * uncertainty and compared as ratios within one measurement. */
#ifndef RB_STATS_H
#define RB_STATS_H

#include <stddef.h>

typedef struct {
    double median, low, high; /* the interval [low, high] holds the true median with `level` */
    double level;             /* the interval's coverage, at least the level asked for, or the
                               * coverage of [min, max] when too few values reach that */
} rb_interval;

/* The median of the n values (n >= 1) and the interval [x_(k), x_(n+1-k)] of the sorted
 * values with the largest k whose coverage 1 - 2 P(B <= k - 1), B ~ Binomial(n, 1/2), is at
 * least level (0.95); below 6 values no k reaches 0.95 and the interval is [min, max] with
 * its own coverage 1 - 2^(1-n). Sorts v in place. */
rb_interval rb_median_interval(double *v, size_t n, double level);

/* P(B <= k) for B ~ Binomial(n, 1/2). */
double rb_binomial_half_cdf(size_t n, size_t k);

#endif
