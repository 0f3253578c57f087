#include "device/cl.h"

#include "config.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

const char *rb_cl_error_name(cl_int err)
{
    switch (err) {
#define E(code) case code: return #code;
    E(CL_SUCCESS) E(CL_DEVICE_NOT_FOUND) E(CL_DEVICE_NOT_AVAILABLE) E(CL_COMPILER_NOT_AVAILABLE)
    E(CL_MEM_OBJECT_ALLOCATION_FAILURE) E(CL_OUT_OF_RESOURCES) E(CL_OUT_OF_HOST_MEMORY)
    E(CL_PROFILING_INFO_NOT_AVAILABLE) E(CL_MEM_COPY_OVERLAP) E(CL_IMAGE_FORMAT_MISMATCH)
    E(CL_IMAGE_FORMAT_NOT_SUPPORTED) E(CL_BUILD_PROGRAM_FAILURE) E(CL_MAP_FAILURE)
    E(CL_MISALIGNED_SUB_BUFFER_OFFSET) E(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
    E(CL_COMPILE_PROGRAM_FAILURE) E(CL_LINKER_NOT_AVAILABLE) E(CL_LINK_PROGRAM_FAILURE)
    E(CL_DEVICE_PARTITION_FAILED) E(CL_KERNEL_ARG_INFO_NOT_AVAILABLE) E(CL_INVALID_VALUE)
    E(CL_INVALID_DEVICE_TYPE) E(CL_INVALID_PLATFORM) E(CL_INVALID_DEVICE) E(CL_INVALID_CONTEXT)
    E(CL_INVALID_QUEUE_PROPERTIES) E(CL_INVALID_COMMAND_QUEUE) E(CL_INVALID_HOST_PTR)
    E(CL_INVALID_MEM_OBJECT) E(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR) E(CL_INVALID_IMAGE_SIZE)
    E(CL_INVALID_SAMPLER) E(CL_INVALID_BINARY) E(CL_INVALID_BUILD_OPTIONS) E(CL_INVALID_PROGRAM)
    E(CL_INVALID_PROGRAM_EXECUTABLE) E(CL_INVALID_KERNEL_NAME) E(CL_INVALID_KERNEL_DEFINITION)
    E(CL_INVALID_KERNEL) E(CL_INVALID_ARG_INDEX) E(CL_INVALID_ARG_VALUE) E(CL_INVALID_ARG_SIZE)
    E(CL_INVALID_KERNEL_ARGS) E(CL_INVALID_WORK_DIMENSION) E(CL_INVALID_WORK_GROUP_SIZE)
    E(CL_INVALID_WORK_ITEM_SIZE) E(CL_INVALID_GLOBAL_OFFSET) E(CL_INVALID_EVENT_WAIT_LIST)
    E(CL_INVALID_EVENT) E(CL_INVALID_OPERATION) E(CL_INVALID_GL_OBJECT)
    E(CL_INVALID_BUFFER_SIZE) E(CL_INVALID_MIP_LEVEL) E(CL_INVALID_GLOBAL_WORK_SIZE)
    E(CL_INVALID_PROPERTY) E(CL_INVALID_IMAGE_DESCRIPTOR) E(CL_INVALID_COMPILER_OPTIONS)
    E(CL_INVALID_LINKER_OPTIONS) E(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef E
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR";
    }
    return "unknown OpenCL error";
}

/* Every device of every platform, in the order `devices` numbers them. */
static int enumerate(cl_platform_id *platform_of, cl_device_id *devices, cl_uint *count)
{
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_uint np = 0;
    cl_int err = clGetPlatformIDs(MAX_PLATFORMS, platforms, &np);
    *count = 0;
    if (err == -1001 || (err == CL_SUCCESS && np == 0)) {
        rb_error("no OpenCL platform found: install PoCL (apt-get install pocl-opencl-icd) "
                 "or your GPU vendor's OpenCL driver");
        return RB_ERR_RUNTIME;
    }
    if (err != CL_SUCCESS) {
        rb_error("clGetPlatformIDs failed: %s", rb_cl_error_name(err));
        return RB_ERR_RUNTIME;
    }
    for (cl_uint p = 0; p < np && p < MAX_PLATFORMS; p++) {
        cl_uint nd = 0;
        err = clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES - *count,
                             devices + *count, &nd);
        if (err == CL_DEVICE_NOT_FOUND) continue;
        if (err != CL_SUCCESS) {
            rb_error("clGetDeviceIDs failed: %s", rb_cl_error_name(err));
            return RB_ERR_RUNTIME;
        }
        if (nd > MAX_DEVICES - *count) nd = MAX_DEVICES - *count;
        for (cl_uint d = 0; d < nd; d++) platform_of[*count + d] = platforms[p];
        *count += nd;
    }
    if (*count == 0) {
        rb_error("no OpenCL device found: install PoCL (apt-get install pocl-opencl-icd) "
                 "or your GPU vendor's OpenCL driver");
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

static void device_string(cl_device_id d, cl_device_info what, char *buf, size_t size)
{
    if (clGetDeviceInfo(d, what, size, buf, NULL) != CL_SUCCESS) snprintf(buf, size, "?");
}

static int has_fp64(cl_device_id d)
{
    char ext[8192] = "";
    device_string(d, CL_DEVICE_EXTENSIONS, ext, sizeof ext);
    return strstr(ext, "cl_khr_fp64") != NULL;
}

static const char *type_name(cl_device_id d)
{
    cl_device_type t = 0;
    clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof t, &t, NULL);
    if (t & CL_DEVICE_TYPE_GPU) return "gpu";
    if (t & CL_DEVICE_TYPE_CPU) return "cpu";
    if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    return "other";
}

int rb_cl_list_devices(FILE *out)
{
    cl_platform_id platform_of[MAX_DEVICES];
    cl_device_id devices[MAX_DEVICES];
    cl_uint n;
    int st = enumerate(platform_of, devices, &n);
    if (st) return st;
    fprintf(out, "%-5s %-28s %-50s %-6s %-6s %-5s %s\n", "index", "platform", "device", "type",
            "opencl", "units", "fp64");
    for (cl_uint i = 0; i < n; i++) {
        char platform[256], name[256], version[128];
        cl_uint units = 0;
        if (clGetPlatformInfo(platform_of[i], CL_PLATFORM_NAME, sizeof platform, platform, NULL))
            snprintf(platform, sizeof platform, "?");
        device_string(devices[i], CL_DEVICE_NAME, name, sizeof name);
        device_string(devices[i], CL_DEVICE_VERSION, version, sizeof version);
        /* "OpenCL 3.0 PoCL HSTR: ..." -> "3.0": the version is the second word */
        char *num = strchr(version, ' ');
        if (num) memmove(version, num + 1, strlen(num));
        if ((num = strchr(version, ' '))) *num = '\0';
        clGetDeviceInfo(devices[i], CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, NULL);
        fprintf(out, "%-5u %-28s %-50s %-6s %-6s %-5u %s\n", i, platform, name,
                type_name(devices[i]), version, units, has_fp64(devices[i]) ? "yes" : "no");
    }
    return RB_OK;
}

int rb_cl_device_index(const char *arg, int *index)
{
    const char *text = arg ? arg : getenv("RECONBENCH_DEVICE");
    *index = 0;
    if (!text || !*text) return RB_OK;
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end || errno || v < 0 || v > MAX_DEVICES) {
        rb_error("bad device index '%s'%s (expected a number from reconbench devices)", text,
                 arg ? "" : " in RECONBENCH_DEVICE");
        return RB_ERR_INPUT;
    }
    *index = (int)v;
    return RB_OK;
}

const char *rb_cl_kernels_dir(const char *arg)
{
    const char *env = getenv("RECONBENCH_KERNELS");
    if (arg) return arg;
    return env && *env ? env : RB_KERNELS_DIR;
}

/* RECONBENCH_MAX_ALLOC, RECONBENCH_MAX_CONSTANT: lower limits than the device's on one buffer
 * and on a __constant argument, so that tests reach them with small jobs. */
static int lower_limit(const char *name, cl_ulong *limit)
{
    const char *text = getenv(name);
    if (!text || !*text) return RB_OK;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (end == text || *end || errno || v == 0) {
        rb_error("bad %s '%s' (expected a number of bytes, at least 1)", name, text);
        return RB_ERR_INPUT;
    }
    if (v < *limit) *limit = v;
    return RB_OK;
}

/* RECONBENCH_NO_FP64=1: the device taken as one without cl_khr_fp64, every kernel in float;
 * RECONBENCH_NO_IMAGES=1: without images (for tests). */
static int env_flag(const char *name) { return getenv(name) && strcmp(getenv(name), "1") == 0; }

/* What the kernels' launches and arguments must fit. */
static int device_limits(rb_cl *cl)
{
    int st = RB_OK;
    cl_uint dims = 0;
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof cl->max_alloc,
                                &cl->max_alloc, NULL));
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof cl->global_mem,
                                &cl->global_mem, NULL));
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE,
                                sizeof cl->max_constant, &cl->max_constant, NULL));
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_LOCAL_MEM_SIZE, sizeof cl->local_mem,
                                &cl->local_mem, NULL));
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_MAX_WORK_ITEM_DIMENSIONS, sizeof dims,
                                &dims, NULL));
    size_t sizes[16] = {0};
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_MAX_WORK_ITEM_SIZES,
                                (dims < 16 ? dims : 16) * sizeof(size_t), sizes, NULL));
    for (int d = 0; d < 3; d++) cl->max_item[d] = d < (int)dims ? sizes[d] : 1;
    RB_CL_CHECK(clGetDeviceInfo(cl->device, CL_DEVICE_IMAGE_SUPPORT, sizeof cl->images,
                                &cl->images, NULL));
    if (cl->images) {
        static const cl_device_info sides[3] = {CL_DEVICE_IMAGE3D_MAX_WIDTH,
                                                CL_DEVICE_IMAGE3D_MAX_HEIGHT,
                                                CL_DEVICE_IMAGE3D_MAX_DEPTH};
        for (int a = 0; a < 3; a++)
            RB_CL_CHECK(clGetDeviceInfo(cl->device, sides[a], sizeof cl->image3d_max[a],
                                        &cl->image3d_max[a], NULL));
    }
    if (env_flag("RECONBENCH_NO_IMAGES")) cl->images = CL_FALSE;
    if (env_flag("RECONBENCH_NO_FP64")) cl->fp64 = 0;
    if ((st = lower_limit("RECONBENCH_MAX_ALLOC", &cl->max_alloc))) return st;
    st = lower_limit("RECONBENCH_MAX_CONSTANT", &cl->max_constant);
cleanup:
    return st;
}

/* RECONBENCH_TRACE=FILE: every program build appended to FILE as a line "build FILE OPTIONS",
 * every kernel launch as "launch NAME ITEMS" (for the tests that check what was built and
 * what ran: the strict compile's and Oclgrind's). */
static int open_trace(rb_cl *cl)
{
    const char *path = getenv("RECONBENCH_TRACE");
    if (!path || !*path) return RB_OK;
    if (!(cl->trace = fopen(path, "a"))) {
        rb_error("cannot open RECONBENCH_TRACE '%s': %s", path, strerror(errno));
        return RB_ERR_INPUT;
    }
    return RB_OK;
}

int rb_cl_open(rb_cl *cl, int index, const char *kernels_dir)
{
    cl_platform_id platform_of[MAX_DEVICES];
    cl_device_id devices[MAX_DEVICES];
    cl_uint n;
    int st = RB_OK;
    cl_int err;
    memset(cl, 0, sizeof *cl);
    if ((st = enumerate(platform_of, devices, &n))) return st;
    if ((cl_uint)index >= n) {
        rb_error("device %d does not exist: %u device%s, indices 0 to %u (see reconbench devices)",
                 index, n, n == 1 ? "" : "s", n - 1);
        return RB_ERR_INPUT;
    }
    if (strlen(kernels_dir) >= sizeof cl->kernels_dir) {
        rb_error("kernel folder path too long: '%s'", kernels_dir);
        return RB_ERR_INPUT;
    }
    strcpy(cl->kernels_dir, kernels_dir);
    cl->platform = platform_of[index];
    cl->device = devices[index];
    cl->fp64 = has_fp64(cl->device);
    device_string(cl->device, CL_DEVICE_NAME, cl->device_name, sizeof cl->device_name);
    device_string(cl->device, CL_DRIVER_VERSION, cl->driver, sizeof cl->driver);
    RB_CL_CHECK(clGetPlatformInfo(cl->platform, CL_PLATFORM_NAME, sizeof cl->platform_name,
                                  cl->platform_name, NULL));
    if ((st = device_limits(cl)) || (st = open_trace(cl))) goto cleanup;
    cl->context = clCreateContext(NULL, 1, &cl->device, NULL, NULL, &err);
    RB_CL_CHECK(err);
    cl->queue = clCreateCommandQueue(cl->context, cl->device, CL_QUEUE_PROFILING_ENABLE, &err);
    RB_CL_CHECK(err);
    return RB_OK;
cleanup:
    rb_cl_close(cl);
    return st;
}

struct rb_cl_cached_program {
    char *file, *options;
    cl_program program;
};

void rb_cl_close(rb_cl *cl)
{
    for (int i = 0; i < cl->nprograms; i++) {
        clReleaseProgram(cl->programs[i].program);
        free(cl->programs[i].file);
        free(cl->programs[i].options);
    }
    free(cl->programs);
    cl->programs = NULL;
    cl->nprograms = cl->program_cap = 0;
    if (cl->queue) clReleaseCommandQueue(cl->queue);
    if (cl->context) clReleaseContext(cl->context);
    if (cl->trace) fclose(cl->trace);
    cl->queue = NULL;
    cl->context = NULL;
    cl->trace = NULL;
}

static void print_build_log(rb_cl *cl, cl_program program, const char *path)
{
    size_t size = 0;
    clGetProgramBuildInfo(program, cl->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &size);
    char *log = malloc(size + 1);
    if (log && clGetProgramBuildInfo(program, cl->device, CL_PROGRAM_BUILD_LOG, size, log, NULL) ==
                   CL_SUCCESS) {
        log[size] = '\0';
        fprintf(stderr, "--- build log of %s ---\n%s\n--- end of build log ---\n", path, log);
    }
    free(log);
}

static cl_program cached_program(const rb_cl *cl, const char *file, const char *options)
{
    for (int i = 0; i < cl->nprograms; i++)
        if (!strcmp(cl->programs[i].file, file) && !strcmp(cl->programs[i].options, options))
            return cl->programs[i].program;
    return NULL;
}

/* Keeps a reference to a built program for the run (a full memory only costs rebuilding). */
static void cache_program(rb_cl *cl, const char *file, const char *options, cl_program program)
{
    if (cl->nprograms == cl->program_cap) {
        int cap = cl->program_cap ? 2 * cl->program_cap : 16;
        struct rb_cl_cached_program *grown = realloc(cl->programs, cap * sizeof *grown);
        if (!grown) return;
        cl->programs = grown;
        cl->program_cap = cap;
    }
    struct rb_cl_cached_program *c = &cl->programs[cl->nprograms];
    if (!(c->file = strdup(file)) || !(c->options = strdup(options))) {
        free(c->file);
        return;
    }
    if (clRetainProgram(program) != CL_SUCCESS) {
        free(c->file);
        free(c->options);
        return;
    }
    c->program = program;
    cl->nprograms++;
}

static int build_program(rb_cl *cl, const char *file, const char *options, cl_program *program);

int rb_cl_build(rb_cl *cl, const char *file, const char *options, cl_program *program)
{
    if ((*program = cached_program(cl, file, options))) {
        cl_int err = clRetainProgram(*program);
        if (err == CL_SUCCESS) return RB_OK;
        rb_error("clRetainProgram failed: %s", rb_cl_error_name(err));
        *program = NULL;
        return RB_ERR_RUNTIME;
    }
    int st = build_program(cl, file, options, program);
    if (st == RB_OK) cache_program(cl, file, options, *program);
    return st;
}

static int build_program(rb_cl *cl, const char *file, const char *options, cl_program *program)
{
    char path[4200], flags[8192];
    int st = RB_OK;
    cl_int err;
    snprintf(path, sizeof path, "%s/%s", cl->kernels_dir, file);
    char *source = rb_read_file(path);
    *program = NULL;
    if (!source) {
        rb_error("kernel file '%s' not found (give the kernel folder with --kernels DIR or "
                 "RECONBENCH_KERNELS)", path);
        return RB_ERR_RUNTIME;
    }
    snprintf(flags, sizeof flags, "-I %s -cl-std=CL1.2 %s", cl->kernels_dir, options);
    if (cl->trace) fprintf(cl->trace, "build %s %s\n", file, options), fflush(cl->trace);
    *program = clCreateProgramWithSource(cl->context, 1, (const char **)&source, NULL, &err);
    RB_CL_CHECK(err);
    err = clBuildProgram(*program, 1, &cl->device, flags, NULL, NULL);
    if (err != CL_SUCCESS) {
        rb_error("building %s (options: %s) failed: %s", path, flags, rb_cl_error_name(err));
        print_build_log(cl, *program, path);
        st = RB_ERR_RUNTIME;
    }
cleanup:
    free(source);
    if (st && *program) {
        clReleaseProgram(*program);
        *program = NULL;
    }
    return st;
}

int rb_cl_kernel(cl_program program, const char *name, cl_kernel *kernel)
{
    cl_int err;
    *kernel = clCreateKernel(program, name, &err);
    if (err != CL_SUCCESS) {
        rb_error("clCreateKernel(%s) failed: %s", name, rb_cl_error_name(err));
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

/* RB_ERR_INPUT, saying so, when `bytes` (of what: "a device buffer", ...) is more than the
 * device allows in one allocation or holds at all. */
static int check_fits(const rb_cl *cl, size_t bytes, const char *what)
{
    if (bytes <= cl->max_alloc && bytes <= cl->global_mem) return RB_OK;
    int one = cl->max_alloc <= cl->global_mem;
    rb_error("the job needs %s of %.1f MiB, more than '%s' allows %s (%.1f MiB, %s): ask for "
             "fewer points, a smaller image or a smaller volume",
             what, bytes / 1048576.0, cl->device_name, one ? "in one buffer" : "in all",
             (one ? cl->max_alloc : cl->global_mem) / 1048576.0,
             one ? "CL_DEVICE_MAX_MEM_ALLOC_SIZE" : "CL_DEVICE_GLOBAL_MEM_SIZE");
    return RB_ERR_INPUT;
}

int rb_cl_buffer(rb_cl *cl, cl_mem_flags flags, size_t bytes, const void *src, cl_mem *mem)
{
    cl_int err;
    *mem = NULL;
    int st = check_fits(cl, bytes, "a device buffer");
    if (st) return st;
    if (src) flags |= CL_MEM_COPY_HOST_PTR;
    *mem = clCreateBuffer(cl->context, flags, bytes, (void *)src, &err);
    if (err != CL_SUCCESS) {
        rb_error("clCreateBuffer of %zu bytes failed: %s", bytes, rb_cl_error_name(err));
        *mem = NULL;
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

int rb_cl_image3d(rb_cl *cl, const int n[3], const float *samples, const char *what,
                  cl_mem *mem)
{
    cl_int err;
    *mem = NULL;
    if (!cl->images) {
        rb_error("'%s' needs image support, which '%s' lacks (CL_DEVICE_IMAGE_SUPPORT false): "
                 "use its emulation (weights=8bit) or the software filter", what, cl->device_name);
        return RB_ERR_INPUT;
    }
    for (int a = 0; a < 3; a++)
        if ((size_t)n[a] > cl->image3d_max[a]) {
            rb_error("%s: a %dx%dx%d volume is larger than '%s' takes as an image (at most "
                     "%zux%zux%zu)", what, n[0], n[1], n[2], cl->device_name, cl->image3d_max[0],
                     cl->image3d_max[1], cl->image3d_max[2]);
            return RB_ERR_INPUT;
        }
    int st = check_fits(cl, (size_t)n[0] * n[1] * n[2] * sizeof(float), "a 3D image");
    if (st) return st;
    const cl_image_format format = {CL_R, CL_FLOAT};
    cl_image_desc desc = {.image_type = CL_MEM_OBJECT_IMAGE3D, .image_width = (size_t)n[0],
                          .image_height = (size_t)n[1], .image_depth = (size_t)n[2]};
    *mem = clCreateImage(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, &format, &desc,
                         (void *)samples, &err);
    if (err != CL_SUCCESS) {
        rb_error("clCreateImage of a %dx%dx%d CL_R CL_FLOAT image failed: %s", n[0], n[1], n[2],
                 rb_cl_error_name(err));
        *mem = NULL;
        return RB_ERR_RUNTIME;
    }
    return RB_OK;
}

int rb_cl_real_buffer(rb_cl *cl, int fp64, const double *v, size_t n, cl_mem *mem)
{
    if (fp64) return rb_cl_buffer(cl, CL_MEM_READ_ONLY, n * sizeof(double), v, mem);
    float *tmp = malloc((n ? n : 1) * sizeof(float));
    if (!tmp) {
        rb_error("out of memory for a buffer of %zu numbers", n);
        return RB_ERR_RUNTIME;
    }
    for (size_t i = 0; i < n; i++) tmp[i] = (float)v[i];
    int st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, n * sizeof(float), tmp, mem);
    free(tmp);
    return st;
}

void rb_cl_words_option(const rb_cl *cl, const rb_filter *f, int fp64, char *options,
                        size_t size)
{
    size_t bytes = rb_filter_word_count(f) * (fp64 ? sizeof(double) : sizeof(float));
    size_t used = strlen(options);
    if (bytes > cl->max_constant && used < size)
        snprintf(options + used, size - used, " -DRB_WORDS_GLOBAL");
}

int rb_cl_filter_buffer(rb_cl *cl, const rb_filter *f, int fp64, cl_mem *mem)
{
    size_t n = rb_filter_word_count(f);
    double *words = malloc(n * sizeof *words);
    if (!words) {
        rb_error("out of memory for the filter's words");
        return RB_ERR_RUNTIME;
    }
    rb_filter_words(f, words);
    int st = rb_cl_real_buffer(cl, fp64, words, n, mem);
    free(words);
    return st;
}

static int event_ms(cl_event event, double *ms)
{
    cl_ulong t0, t1;
    int st = RB_OK;
    RB_CL_CHECK(clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_START, sizeof t0, &t0, NULL));
    RB_CL_CHECK(clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_END, sizeof t1, &t1, NULL));
    *ms = (double)(t1 - t0) * 1e-6;
cleanup:
    return st;
}

int rb_cl_set_args(cl_kernel kernel, const rb_cl_arg *args, size_t count)
{
    for (cl_uint i = 0; i < count; i++) {
        cl_int err = clSetKernelArg(kernel, i, args[i].size, args[i].value);
        if (err != CL_SUCCESS) {
            rb_error("clSetKernelArg(%u) failed: %s", i, rb_cl_error_name(err));
            return RB_ERR_RUNTIME;
        }
    }
    return RB_OK;
}

static void trace_launch(FILE *trace, const rb_cl_launch *l)
{
    char name[256] = "?";
    size_t items = 1;
    clGetKernelInfo(l->kernel, CL_KERNEL_FUNCTION_NAME, sizeof name, name, NULL);
    for (cl_uint d = 0; d < l->dims; d++) items *= l->global[d];
    fprintf(trace, "launch %s %zu\n", name, items);
    fflush(trace);
}

int rb_cl_run_once(rb_cl *cl, const rb_cl_launch *launches, int count, double *ms)
{
    int st = RB_OK, made = 0;
    cl_event ev[RB_CL_JOB_KERNELS] = {NULL};
    *ms = 0;
    if (count == 0) return RB_OK;
    if (count > (int)RB_COUNT(ev)) {
        rb_error("at most %d kernels in a timed sequence", (int)RB_COUNT(ev));
        return RB_ERR_RUNTIME;
    }
    for (made = 0; made < count; made++) {
        const rb_cl_launch *l = &launches[made];
        RB_CL_CHECK(clEnqueueNDRangeKernel(cl->queue, l->kernel, l->dims, NULL, l->global,
                                           l->local[0] ? l->local : NULL, 0, NULL, &ev[made]));
        if (cl->trace) trace_launch(cl->trace, l);
    }
    RB_CL_CHECK(clWaitForEvents((cl_uint)count, ev));
    for (int i = 0; i < count && !st; i++) {
        double one = 0;
        if (!(st = event_ms(ev[i], &one))) *ms += one;
    }
cleanup:
    for (int i = 0; i < made; i++) clReleaseEvent(ev[i]);
    return st;
}

int rb_cl_job_run(rb_cl *cl, const rb_cl_job *j, double *ms)
{
    double unused;
    return rb_cl_run_once(cl, j->launches, j->nlaunches, ms ? ms : &unused);
}

void rb_cl_job_release(rb_cl_job *j)
{
    for (int i = 0; i < RB_CL_JOB_BUFFERS; i++)
        if (j->buffers[i]) clReleaseMemObject(j->buffers[i]);
    for (int i = 0; i < RB_CL_JOB_KERNELS; i++)
        if (j->kernels[i]) clReleaseKernel(j->kernels[i]);
    if (j->program) clReleaseProgram(j->program);
    memset(j, 0, sizeof *j);
}

int rb_cl_launch_sized(rb_cl *cl, cl_kernel k, cl_uint dims, const size_t *items,
                       const size_t *local, rb_cl_launch *launch)
{
    size_t limit = 0, group = 1;
    if (rb_cl_group_limit(cl, k, &limit)) return RB_ERR_RUNTIME;
    *launch = (rb_cl_launch){k, dims, {0}, {0}};
    for (cl_uint d = 0; d < dims; d++) {
        launch->local[d] = local[d];
        while (launch->local[d] > cl->max_item[d]) launch->local[d] /= 2;
        group *= launch->local[d];
    }
    while (group > limit) {
        cl_uint larger = 0;
        for (cl_uint d = 1; d < dims; d++)
            if (launch->local[d] > launch->local[larger]) larger = d;
        group /= launch->local[larger];
        group *= launch->local[larger] /= 2;
    }
    for (cl_uint d = 0; d < dims; d++)
        launch->global[d] = (items[d] + launch->local[d] - 1) / launch->local[d] * launch->local[d];
    return RB_OK;
}

int rb_cl_group_limit(rb_cl *cl, cl_kernel k, size_t *limit)
{
    int st = RB_OK;
    RB_CL_CHECK(clGetKernelWorkGroupInfo(k, cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof *limit,
                                         limit, NULL));
cleanup:
    return st;
}

int rb_cl_read_reals(rb_cl *cl, int fp64, cl_mem mem, size_t n, double *out)
{
    int st = RB_OK;
    float *tmp = NULL;
    if (fp64) {
        RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, mem, CL_TRUE, 0, n * sizeof(double), out, 0,
                                        NULL, NULL));
        return RB_OK;
    }
    if (!(tmp = malloc(n * sizeof(float)))) {
        rb_error("out of memory reading %zu numbers from the device", n);
        return RB_ERR_RUNTIME;
    }
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, mem, CL_TRUE, 0, n * sizeof(float), tmp, 0, NULL,
                                    NULL));
    for (size_t i = 0; i < n; i++) out[i] = tmp[i];
cleanup:
    free(tmp);
    return st;
}
