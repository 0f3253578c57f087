/* Resampling a volume onto a new lattice parallel to its own (SPEC §12, the paper's O(r)
 * resampling algorithm): output sample j of axis a sits at lattice position
 * offset[a] + j / scale[a] of the input. Two paths on the device that must agree within 1e-6:
 * separable (three passes, one axis at a time, O(r) per output sample) and brute force (the
 * probe at every output point, O(r^3)). Output: a raw float volume with an NRRD header. */
#ifndef RB_RESAMPLE_H
#define RB_RESAMPLE_H

#include "device/cl.h"
#include "jobs/reconstruction.h"

enum { RB_RESAMPLE_SEPARABLE, RB_RESAMPLE_BRUTE_FORCE };

typedef struct {
    const rb_reconstruction *recon; /* not the exact signal */
    double scale[3];         /* output samples per input sample, > 0 */
    double offset[3];        /* input lattice position of output sample 0 */
    int size[3];             /* output samples per axis (0: to the input lattice's end) */
} rb_resample_job;

/* Output samples per axis of the job on an input lattice of n samples per axis: size, or
 * floor((n - 1 - offset) * scale) + 1 (at least 1). */
void rb_resample_size(const rb_resample_job *job, const int n[3], int size[3]);

/* The resampled volume (rb_resample_size, x fastest) into out, by the method: prepared, run
 * once (separable: the three passes) and read. A spherical filter has no separable path:
 * RB_ERR_INPUT, saying so. */
int rb_resample(rb_cl *cl, const rb_resample_job *job, int method, float *out);

/* The job set up on the device by the method, to run again and again (rb_cl_run_once over
 * j's launches; j's result holds the output, as the device's real). */
int rb_resample_prepare(rb_cl *cl, const rb_resample_job *job, int method, rb_cl_job *j);

/* The output the last run of j (prepared for the job) left, into out as rb_resample writes
 * it. */
int rb_resample_read(rb_cl *cl, const rb_resample_job *job, const rb_cl_job *j, float *out);

/* Writes out as an NRRD file (header, then raw little-endian floats), atomically. */
int rb_resample_write_nrrd(const char *path, const rb_resample_job *job, const float *out);

#endif
