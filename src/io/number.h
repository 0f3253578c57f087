/* Numbers as text in the shortest form that reads back exactly: CSV cells and canonical
 * specs. Library code never calls setlocale, so the decimal point is '.'. */
#ifndef RB_NUMBER_H
#define RB_NUMBER_H

#include <stddef.h>

/* Shortest "%.*g" that reads back as exactly v (at most 17 digits). */
void rb_format_double(char *buf, size_t size, double v);

/* Shortest "%.*g" that reads back as exactly the float v (at most 9 digits). */
void rb_format_float(char *buf, size_t size, float v);

#endif
