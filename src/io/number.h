/* Numbers as text in the shortest form that reads back exactly: CSV cells and canonical
 * specs. Library code never calls setlocale, so the decimal point is '.'. */
#ifndef RB_NUMBER_H
#define RB_NUMBER_H

#include <stddef.h>

/* Shortest "%.*g" that reads back as exactly v (at most 17 digits). */
void rb_format_double(char *buf, size_t size, double v);

/* Shortest "%.*g" that reads back as exactly the float v (at most 9 digits). */
void rb_format_float(char *buf, size_t size, float v);

/* v rounded to `places` decimal places (what a computation holds: no digit beyond), then in
 * the shortest form that reads back as that (so no trailing zeros; 0 for what rounds to 0,
 * of either sign). */
void rb_format_rounded(char *buf, size_t size, double v, int places);

#endif
