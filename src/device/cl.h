/* OpenCL runtime layer: device enumeration and choice, context and profiling queue, programs
 * built from the kernel folder, error names, event timing. */
#ifndef RB_CL_H
#define RB_CL_H

#include <CL/cl.h> /* CL_TARGET_OPENCL_VERSION: meson.build */
#include <stdio.h>

#include "common.h"
#include "catalogue/catalogue.h"

typedef struct {
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue; /* in order, profiling enabled */
    char kernels_dir[4096];
    char platform_name[256];
    char device_name[256];
    char driver[128];
    int fp64;                       /* cl_khr_fp64 (RECONBENCH_NO_FP64=1: taken as absent) */
    cl_ulong max_alloc, global_mem; /* CL_DEVICE_MAX_MEM_ALLOC_SIZE, CL_DEVICE_GLOBAL_MEM_SIZE */
    cl_ulong max_constant;          /* CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE (or RECONBENCH_MAX_CONSTANT) */
    cl_ulong local_mem;             /* CL_DEVICE_LOCAL_MEM_SIZE */
    size_t max_item[3];             /* CL_DEVICE_MAX_WORK_ITEM_SIZES (1 past the device's dims) */
    cl_bool images;                 /* CL_DEVICE_IMAGE_SUPPORT (RECONBENCH_NO_IMAGES=1: false) */
    FILE *trace;                    /* RECONBENCH_TRACE's file (builds, launches), or null */
    size_t image3d_max[3];          /* CL_DEVICE_IMAGE3D_MAX_WIDTH, _HEIGHT, _DEPTH */
    struct rb_cl_cached_program *programs; /* built programs by (file, options), for the run */
    int nprograms, program_cap;
} rb_cl;

/* The name of an OpenCL status code ("CL_OUT_OF_RESOURCES"). */
const char *rb_cl_error_name(cl_int err);

/* Checks an OpenCL call; on failure reports call, error name and place, sets st to
 * RB_ERR_RUNTIME and jumps to the function's cleanup label. */
#define RB_CL_CHECK(call)                                                                     \
    do {                                                                                      \
        cl_int rb_cl_status_ = (call);                                                        \
        if (rb_cl_status_ != CL_SUCCESS) {                                                    \
            rb_error("%s failed: %s (%s:%d)", #call, rb_cl_error_name(rb_cl_status_),         \
                     __FILE__, __LINE__);                                                     \
            st = RB_ERR_RUNTIME;                                                              \
            goto cleanup;                                                                     \
        }                                                                                     \
    } while (0)

/* Prints every device of every platform: index, platform, device, type, OpenCL version,
 * compute units, fp64. */
int rb_cl_list_devices(FILE *out);

/* Device index from the --device argument, else RECONBENCH_DEVICE, else 0. */
int rb_cl_device_index(const char *arg, int *index);

/* Kernel folder from the --kernels argument, else RECONBENCH_KERNELS, else the built-in. */
const char *rb_cl_kernels_dir(const char *arg);

/* Opens device `index` (as numbered by rb_cl_list_devices) with a profiling queue. The
 * environment variable RECONBENCH_MAX_ALLOC (bytes) lowers the largest buffer the device is
 * taken to allow, so that tests can reach that limit with small jobs. */
int rb_cl_open(rb_cl *cl, int index, const char *kernels_dir);

void rb_cl_close(rb_cl *cl);

/* Builds kernels_dir/file with -I kernels_dir and the given options, once per run: a program
 * built before with the same file and options comes from the cache (retained: the caller
 * releases it either way). Prints the build log on failure. */
int rb_cl_build(rb_cl *cl, const char *file, const char *options, cl_program *program);

/* Creates a kernel of a built program, naming it on failure. */
int rb_cl_kernel(cl_program program, const char *name, cl_kernel *kernel);

/* A buffer of `bytes`, copied from host when src is non-null. More than the device allows in
 * one buffer (or holds at all) is refused before allocating: RB_ERR_INPUT, saying so. */
int rb_cl_buffer(rb_cl *cl, cl_mem_flags flags, size_t bytes, const void *src, cl_mem *mem);

/* A read-only 3D image (CL_R, CL_FLOAT) of the n[0] x n[1] x n[2] samples, x fastest, for the
 * texture unit's filtering. RB_ERR_INPUT, naming the device and `what` needs it, when the
 * device has no images or takes none so large. */
int rb_cl_image3d(rb_cl *cl, const int n[3], const float *samples, const char *what,
                  cl_mem *mem);

/* A read-only buffer of host doubles as the device's real: double with fp64, else float. */
int rb_cl_real_buffer(rb_cl *cl, int fp64, const double *v, size_t n, cl_mem *mem);

/* Reads n of the device's real (double with fp64, else float) into host doubles. */
int rb_cl_read_reals(rb_cl *cl, int fp64, cl_mem mem, size_t n, double *out);

/* Appends -DRB_WORDS_GLOBAL to a program's options when the filter's words (as the device's
 * real: double with fp64) are more than a __constant argument holds on the device: the
 * kernels then take them from global memory. */
void rb_cl_words_option(const rb_cl *cl, const rb_filter *f, int fp64, char *options,
                        size_t size);
/* A read-only buffer of the filter's words (rb_filter_words) as the device's real. */
int rb_cl_filter_buffer(rb_cl *cl, const rb_filter *f, int fp64, cl_mem *mem);

/* One kernel launch (local[0] == 0: the implementation's choice). */
typedef struct {
    cl_kernel kernel;
    cl_uint dims;
    size_t global[3], local[3];
} rb_cl_launch;

/* Enqueues the launches in order and waits; *ms: their kernel time (profiling events). */
int rb_cl_run_once(rb_cl *cl, const rb_cl_launch *launches, int count, double *ms);

/* A job set up on the device, ready to run again and again (rb_cl_run_once over its
 * launches): the program, kernels and buffers it owns (each job module lays its buffers out
 * in the array; the most, 10, the separable resampling's), and the buffer its output is read
 * from. Zero it before use; rb_cl_job_release frees what it holds. */
#define RB_CL_JOB_KERNELS 3
#define RB_CL_JOB_BUFFERS 10
typedef struct {
    cl_program program;
    cl_kernel kernels[RB_CL_JOB_KERNELS];
    cl_mem buffers[RB_CL_JOB_BUFFERS];
    rb_cl_launch launches[RB_CL_JOB_KERNELS];
    int nlaunches;
    cl_mem result; /* one of buffers */
} rb_cl_job;

void rb_cl_job_release(rb_cl_job *j);

/* Runs the job once (rb_cl_run_once over its launches); its kernel time into *ms where ms is
 * non-null. What a job that only computes runs; timing runs through study/timing.c's rounds. */
int rb_cl_job_run(rb_cl *cl, const rb_cl_job *j, double *ms);

/* The launch of k over items[0..dims) work-items in work-groups of local[0..dims), each side
 * halved to the device's limit on that side, then (the larger first) until the group fits the
 * kernel's limit on the device, the range rounded up to whole groups: the kernels ignore
 * work-items past the items. */
int rb_cl_launch_sized(rb_cl *cl, cl_kernel k, cl_uint dims, const size_t *items,
                       const size_t *local, rb_cl_launch *launch);

/* The kernel's largest work-group size on the device. */
int rb_cl_group_limit(rb_cl *cl, cl_kernel k, size_t *limit);

/* One kernel argument, its size and address (darktable's CLARG idiom): RB_ARG(x) for a value
 * or buffer, RB_LOCAL(bytes) for local memory. */
typedef struct {
    size_t size;
    const void *value;
} rb_cl_arg;
#define RB_ARG(x) ((rb_cl_arg){sizeof(x), &(x)})
#define RB_LOCAL(bytes) ((rb_cl_arg){(bytes), NULL})

/* Sets the kernel's arguments 0, 1, ... from the list, naming the one that failed:
 * rb_cl_args(k, RB_ARG(samples), RB_ARG(lattice), ...). */
#define rb_cl_args(kernel, ...)                                                               \
    rb_cl_set_args(kernel, (const rb_cl_arg[]){__VA_ARGS__},                                  \
                   sizeof((const rb_cl_arg[]){__VA_ARGS__}) / sizeof(rb_cl_arg))
int rb_cl_set_args(cl_kernel kernel, const rb_cl_arg *args, size_t count);

#endif
