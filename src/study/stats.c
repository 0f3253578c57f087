#include "study/stats.h"

#include "common.h"

#include <math.h>

double rb_binomial_half_cdf(size_t n, size_t k)
{
    double sum = 0, log_n = lgamma((double)n + 1) - (double)n * log(2.0);
    for (size_t i = 0; i <= k && i <= n; i++)
        sum += exp(log_n - lgamma((double)i + 1) - lgamma((double)(n - i) + 1));
    return sum < 1 ? sum : 1;
}

rb_interval rb_median_interval(double *v, size_t n, double level)
{
    rb_sort_doubles(v, n);
    rb_interval r = {rb_median_of_sorted(v, n), v[0], v[n - 1], 1 - 2 * rb_binomial_half_cdf(n, 0)};
    /* widen k while [x_(k+1), x_(n-k)] keeps the coverage: 1 - 2 P(B <= k) >= level */
    for (size_t k = 1; 2 * k < n; k++) {
        double coverage = 1 - 2 * rb_binomial_half_cdf(n, k);
        if (coverage < level) break;
        r.low = v[k], r.high = v[n - 1 - k], r.level = coverage;
    }
    return r;
}
