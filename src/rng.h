/* A small seeded generator (splitmix64): the same points for the same seed on every machine. */
#ifndef RB_RNG_H
#define RB_RNG_H

#include <stdint.h>

typedef struct { uint64_t state; } rb_rng;

static inline uint64_t rb_rng_next(rb_rng *r)
{
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [lo, hi). */
static inline double rb_rng_uniform(rb_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * (double)(rb_rng_next(r) >> 11) * 0x1.0p-53;
}

#endif
