#include "io/number.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Whether text reads back as exactly v, as a double or as a float. */
static int reads_back(const char *text, double v, int as_float)
{
    return as_float ? strtof(text, NULL) == (float)v : strtod(text, NULL) == v;
}

/* The shortest text that reads back as exactly v: the fewest "%.*g" digits that do, and, where
 * that takes an exponent, the same digits written out plainly when that is no longer (20, not
 * 2e+01; 1024000, not 1.024e+06; 1e-05 and 1e+20 stay as they are; 0, not -0). */
static void shortest(char *buf, size_t size, double v, int max_digits, int as_float)
{
    if (!buf || size == 0) return;
    if (v == 0) v = 0; /* -0 as 0: the sign of a zero means nothing in a table */
    int digits = 1;
    for (; digits <= max_digits; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (reads_back(buf, v, as_float)) break;
    }
    const char *e = strchr(buf, 'e');
    if (!e) return;
    int decimals = digits - 1 - atoi(e + 1);
    char plain[400];
    snprintf(plain, sizeof plain, "%.*f", decimals > 0 ? decimals : 0, v);
    if (strlen(plain) <= strlen(buf) && strlen(plain) < size && reads_back(plain, v, as_float))
        memcpy(buf, plain, strlen(plain) + 1);
}

void rb_format_double(char *buf, size_t size, double v)
{
    shortest(buf, size, v, 17, 0);
}

void rb_format_float(char *buf, size_t size, float v)
{
    shortest(buf, size, v, 9, 1);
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
