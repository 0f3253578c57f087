/* The sizes of the peak microkernels (kernels/peak.cl), shared with the host that counts
 * their operations (src/jobs/peak.c). */
#ifndef RB_PEAK_H
#define RB_PEAK_H

#define RB_PEAK_FMAS 8192       /* peak_flops: FMAs per work-item (8 float16 chains) */
#define RB_PEAK_STEPS (RB_PEAK_FMAS / (8 * 16))
#define RB_PEAK_LOADS 256       /* peak_gather: random loads per work-item */
#define RB_PEAK_STREAM 16       /* peak_bandwidth: floats read per work-item, one written */
#define RB_PEAK_CACHED_FLOATS 4096 /* peak_load_cached: its array, 16 KiB (inside any L1) */

#endif
