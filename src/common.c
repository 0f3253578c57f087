#include "common.h"

#include <stdarg.h>
#include <stdio.h>

void rb_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("reconbench: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}
