/* The machine's physical limits (issue 15), microkernels in the style of clpeak: the float
 * FMA rate, the rate of random 4-byte loads from an array the size of a volume, of vector loads
 * from the L1 cache, and streaming bandwidth. Sizes: peak.h. */
#include "peak.h"

/* Eight independent chains of float16 FMAs, RB_PEAK_STEPS each, per work-item (enough chains
 * to hide the FMA latency; explicit vectors, as clpeak's: the scalar form with the chains in
 * an array ran at a tenth of this rate on PoCL). The sum is written so nothing is dead. */
__kernel void peak_flops(__global float *out, const float a, const float b)
{
    float16 x0 = (float16)((float)get_global_id(0)), x1 = x0 + 1, x2 = x0 + 2, x3 = x0 + 3;
    float16 x4 = x0 + 4, x5 = x0 + 5, x6 = x0 + 6, x7 = x0 + 7;
    for (int k = 0; k < RB_PEAK_STEPS; k++) {
        x0 = fma(x0, a, b), x1 = fma(x1, a, b), x2 = fma(x2, a, b), x3 = fma(x3, a, b);
        x4 = fma(x4, a, b), x5 = fma(x5, a, b), x6 = fma(x6, a, b), x7 = fma(x7, a, b);
    }
    float16 s = ((x0 + x1) + (x2 + x3)) + ((x4 + x5) + (x6 + x7));
    float8 h = s.lo + s.hi;
    float4 q = h.lo + h.hi;
    out[get_global_id(0)] = (q.x + q.y) + (q.z + q.w);
}

/* RB_PEAK_LOADS loads per work-item, sixteen at a time, at addresses from sixteen linear
 * congruential generators (their top bits index an array of 2^bits floats), summed lane by
 * lane so that the adds do not serialise the loads (one scalar stream a work-item ran at 0.4
 * of this rate). */
__kernel void peak_gather(__global const float *data, const uint bits, __global float *out)
{
    uint16 h = (uint16)((uint)get_global_id(0) * 2654435761u) +
               (uint16)(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16) * 40503u;
    float16 s = 0;
    for (int k = 0; k < RB_PEAK_LOADS / 16; k++) {
        h = h * 1664525u + 1013904223u;
        uint16 i = h >> (32 - bits);
        s += (float16)(data[i.s0], data[i.s1], data[i.s2], data[i.s3], data[i.s4], data[i.s5],
                       data[i.s6], data[i.s7], data[i.s8], data[i.s9], data[i.sa], data[i.sb],
                       data[i.sc], data[i.sd], data[i.se], data[i.sf]);
    }
    float8 o = s.lo + s.hi;
    float4 q = o.lo + o.hi;
    out[get_global_id(0)] = (q.x + q.y) + (q.z + q.w);
}

/* RB_PEAK_LOADS floats per work-item as vectors of sixteen, each at a random place (a multiple
 * of 16 floats, from one generator) in an array of 2^bits floats that lies in the L1 cache
 * (RB_PEAK_CACHED_FLOATS): the least the floats of contiguous rows of taps cost to load. Four
 * sums, so that the adds do not serialise the loads. */
__kernel void peak_load_cached(__global const float *data, const uint bits, __global float *out)
{
    uint h = (uint)get_global_id(0) * 2654435761u + 40503u;
    float16 s[4] = {0, 0, 0, 0};
    for (int k = 0; k < RB_PEAK_LOADS / 16; k++) {
        h = h * 1664525u + 1013904223u;
        s[k % 4] += vload16(h >> (32 - bits + 4), data);
    }
    float16 t = (s[0] + s[1]) + (s[2] + s[3]);
    float8 o = t.lo + t.hi;
    float4 q = o.lo + o.hi;
    out[get_global_id(0)] = (q.x + q.y) + (q.z + q.w);
}

/* Each work-item reads 16 consecutive floats and writes their sum: a stream of reads with a
 * sixteenth as many writes. */
__kernel void peak_bandwidth(__global const float *data, __global float *out)
{
    size_t i = get_global_id(0);
    float16 v = vload16(i, data);
    float8 a = v.lo + v.hi;
    float4 b = a.lo + a.hi;
    float2 c = b.lo + b.hi;
    out[i] = c.x + c.y;
}
