/* Interned tables: the numbers a filter's profile reads (its rb_filter.table) live as long as
 * the program, one copy of each distinct table. */
#ifndef RB_INTERN_H
#define RB_INTERN_H

#include <stddef.h>

/* A lasting copy of values[0..n), the same pointer for equal tables; NULL out of memory. */
const double *rb_table_intern(const double *values, size_t n);

#endif
