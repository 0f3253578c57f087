#include "io/number.h"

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
