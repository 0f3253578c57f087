/* The machine's physical limits (issue 15): the peak microkernels of kernels/peak.cl set up
 * as jobs that the timing rounds run beside the reconstructions. */
#ifndef RB_PEAK_JOB_H
#define RB_PEAK_JOB_H

#include "device/cl.h"

/* RB_PEAK_GATHER: 4-byte loads at random from an array the size of the volume;
 * RB_PEAK_LOAD_CACHED: floats in vectors of sixteen at random from one of RB_PEAK_CACHED_FLOATS
 * (kernels/peak.h), the least a float of a row of taps can cost to load. */
enum { RB_PEAK_FLOPS, RB_PEAK_GATHER, RB_PEAK_BANDWIDTH, RB_PEAK_LOAD_CACHED };

/* The microkernel set up for one run of about a quarter of a second's work on a CPU device;
 * *operations: what one run does (FMAs, 4-byte loads, or bytes moved). `gather_floats`: the
 * random loads' array, at least this many floats (a power of two: the volume's samples, rounded
 * up). */
int rb_peak_prepare(rb_cl *cl, int which, size_t gather_floats, rb_cl_job *j, double *operations);

#endif
