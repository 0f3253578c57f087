#include "io/number.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void rb_format_double(char *buf, size_t size, double v)
{
    if (!buf || size == 0) return;
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (strtod(buf, NULL) == v) return;
    }
}

void rb_format_float(char *buf, size_t size, float v)
{
    if (!buf || size == 0) return;
    for (int digits = 1; digits <= 9; digits++) {
        snprintf(buf, size, "%.*g", digits, (double)v);
        if (strtof(buf, NULL) == v) return;
    }
}

void rb_format_rounded(char *buf, size_t size, double v, int places)
{
    char fixed[64];
    /* beyond 1e15 (or not finite) the places are below the double's own */
    if (isfinite(v) && fabs(v) < 1e15) {
        snprintf(fixed, sizeof fixed, "%.*f", places, v);
        v = strtod(fixed, NULL) + 0.0; /* + 0.0: -0 reads as 0 */
    }
    rb_format_double(buf, size, v);
}
