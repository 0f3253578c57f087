/* Spec strings `family[:key=value,...]` (SPEC §3, §5): splitting into a name and keyed
 * values, and strict number parsing. Shared by the filter and volume parsers. */
#ifndef RB_SPEC_H
#define RB_SPEC_H

#include <stddef.h>

#define RB_SPEC_MAX_KEYS 8
#define RB_SPEC_NAME_MAX 64
#define RB_SPEC_KEY_MAX 32
#define RB_SPEC_VALUE_MAX 4096

typedef struct {
    char key[RB_SPEC_KEY_MAX];
    char value[RB_SPEC_VALUE_MAX];
    int used; /* set by rb_spec_take; leftovers are unknown keys */
} rb_spec_pair;

typedef struct {
    const char *text; /* the whole spec, for messages */
    const char *what; /* "filter" or "volume", for messages */
    char name[RB_SPEC_NAME_MAX];
    int count;
    rb_spec_pair pairs[RB_SPEC_MAX_KEYS];
} rb_spec;

/* Splits text into name and pairs. A piece without '=' continues the previous value, so
 * `n=64,64,32` is one value. Refuses empty specs, empty or duplicated keys, missing values. */
int rb_spec_split(const char *text, const char *what, rb_spec *spec);

/* The value of key, marked used, or NULL when absent. */
const char *rb_spec_take(rb_spec *spec, const char *key);

/* RB_ERR_INPUT naming the first key nobody took, listing the allowed ones. */
int rb_spec_check_used(const rb_spec *spec, const char *allowed);

/* Strict conversions: the whole text, finite; errors name key and text. */
int rb_parse_double(const char *text, const char *key, const char *spec, double *out);
int rb_parse_int(const char *text, const char *key, const char *spec, long lo, long hi,
                 long *out);

#endif
