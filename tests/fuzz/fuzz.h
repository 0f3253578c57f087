/* Shared by the libFuzzer targets (built by `make fuzz` with clang: -Dfuzz=true). */
#ifndef RB_FUZZ_H
#define RB_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* The messages of refused inputs would drown libFuzzer's own output (which it writes through
 * its own copy of stderr, as the sanitizers write to fd 2 directly): send rb_error's to
 * /dev/null. */
static inline void fuzz_quiet(void)
{
    FILE *null = fopen("/dev/null", "w");
    if (null) stderr = null;
}

/* The input as a file's contents, for readers that take a path. */
static inline const char *fuzz_file(const uint8_t *data, size_t size)
{
    static char path[] = "/tmp/rb_fuzzXXXXXX";
    static int fd = -1;
    if (fd < 0 && (fd = mkstemp(path)) < 0) abort();
    if (ftruncate(fd, 0) || pwrite(fd, data, size, 0) != (ssize_t)size) abort();
    return path;
}

#endif
