/* The OpenCL layer: error names, device choice, build failures that show their log. */
#include "testutil.h"

#include "device/cl.h"
#include "jobs/peak.h"
#include "kernels/args.h"
#include "kernels/peak.h"
#include "common.h"

#include <math.h>
#include <stdint.h>

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Runs fn with stderr captured into buf. */
static void capture_stderr(void (*fn)(void *), void *ctx, char *buf, size_t size)
{
    fflush(stderr);
    int saved = dup(2);
    FILE *tmp = tmpfile();
    assert_non_null(tmp);
    dup2(fileno(tmp), 2);
    fn(ctx);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    rewind(tmp);
    size_t n = fread(buf, 1, size - 1, tmp);
    buf[n] = '\0';
    fclose(tmp);
}

static void test_error_names(void **state)
{
    (void)state;
    assert_string_equal(rb_cl_error_name(CL_SUCCESS), "CL_SUCCESS");
    assert_string_equal(rb_cl_error_name(CL_INVALID_VALUE), "CL_INVALID_VALUE");
    assert_string_equal(rb_cl_error_name(CL_BUILD_PROGRAM_FAILURE), "CL_BUILD_PROGRAM_FAILURE");
    assert_string_equal(rb_cl_error_name(-1001), "CL_PLATFORM_NOT_FOUND_KHR");
    assert_string_equal(rb_cl_error_name(-12345), "unknown OpenCL error");
}

static void test_device_index_sources(void **state)
{
    (void)state;
    int index;
    assert_int_equal(rb_cl_device_index("3", &index), RB_OK);
    assert_int_equal(index, 3);
    assert_int_equal(rb_cl_device_index("x", &index), RB_ERR_INPUT);
    assert_int_equal(rb_cl_device_index("-1", &index), RB_ERR_INPUT);
    setenv("RECONBENCH_DEVICE", "2", 1);
    assert_int_equal(rb_cl_device_index(NULL, &index), RB_OK);
    assert_int_equal(index, 2);
    setenv("RECONBENCH_DEVICE", "two", 1);
    assert_int_equal(rb_cl_device_index(NULL, &index), RB_ERR_INPUT);
    unsetenv("RECONBENCH_DEVICE");
    assert_int_equal(rb_cl_device_index(NULL, &index), RB_OK);
    assert_int_equal(index, 0);
}

static void test_missing_device_is_input_error(void **state)
{
    (void)state;
    rb_cl cl;
    assert_int_equal(rb_cl_open(&cl, 63, rb_cl_kernels_dir(NULL)), RB_ERR_INPUT);
}

static void list_devices(void *ctx) { *(int *)ctx = rb_cl_list_devices(stderr); }

/* Every line after the header names a device and ends with its fp64 yes/no. */
static void test_lists_at_least_one_device(void **state)
{
    (void)state;
    char out[8192];
    int st;
    capture_stderr(list_devices, &st, out, sizeof out);
    assert_int_equal(st, RB_OK);
    assert_non_null(strstr(out, "index"));
    assert_true(strstr(out, " yes\n") || strstr(out, " no\n"));
}

typedef struct {
    rb_cl *cl;
    const char *file;
    int status;
} build_ctx;

static void build(void *p)
{
    build_ctx *b = p;
    cl_program program;
    b->status = rb_cl_build(b->cl, b->file, "", &program);
    if (b->status == RB_OK) clReleaseProgram(program);
}

static void test_failed_build_prints_log(void **state)
{
    (void)state;
    char dir[] = "/tmp/rb_test_clXXXXXX", path[128], log[16384];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/broken.cl", dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("__kernel void k(__global float *x) { x[0] = undeclared_name; }\n", fp);
    fclose(fp);
    rb_cl cl;
    tu_open_device(&cl);
    strcpy(cl.kernels_dir, dir);
    build_ctx b = {&cl, "broken.cl", 0};
    capture_stderr(build, &b, log, sizeof log);
    assert_int_equal(b.status, RB_ERR_RUNTIME);
    assert_non_null(strstr(log, "build log"));
    assert_non_null(strstr(log, "undeclared_name"));
    b.file = "missing.cl";
    capture_stderr(build, &b, log, sizeof log);
    assert_int_equal(b.status, RB_ERR_RUNTIME);
    assert_non_null(strstr(log, "missing.cl"));
    rb_cl_close(&cl);
    unlink(path);
    rmdir(dir);
}

typedef struct {
    rb_cl *cl;
    size_t bytes;
    int status;
} alloc_ctx;

static void allocate(void *p)
{
    alloc_ctx *a = p;
    cl_mem mem = NULL;
    a->status = rb_cl_buffer(a->cl, CL_MEM_READ_WRITE, a->bytes, NULL, &mem);
    if (mem) clReleaseMemObject(mem);
}

/* A buffer beyond what the device allows in one allocation is refused before it is asked
 * for, with a message naming the limit; one within it is made. */
static void test_buffer_beyond_device_limit_is_refused(void **state)
{
    (void)state;
    char log[4096];
    rb_cl cl;
    tu_open_device(&cl);
    assert_true(cl.max_alloc > 0 && cl.global_mem >= cl.max_alloc);
    alloc_ctx a = {&cl, (size_t)cl.max_alloc + 1, 0};
    capture_stderr(allocate, &a, log, sizeof log);
    assert_int_equal(a.status, RB_ERR_INPUT);
    assert_non_null(strstr(log, "CL_DEVICE_MAX_MEM_ALLOC_SIZE"));
    assert_non_null(strstr(log, cl.device_name));
    a.bytes = 1 << 20;
    allocate(&a);
    assert_int_equal(a.status, RB_OK);
    rb_cl_close(&cl);
}

/* The shipped kernels build on the test device. */
static void test_kernels_build(void **state)
{
    (void)state;
    rb_cl cl;
    tu_open_device(&cl);
    const char *files[] = {"probe.cl", "filters.cl"};
    for (size_t i = 0; i < RB_COUNT(files); i++) {
        build_ctx b = {&cl, files[i], 0};
        build(&b);
        assert_int_equal(b.status, RB_OK);
    }
    rb_cl_close(&cl);
}

/* The struct arguments (kernels/args.h) have the same layout on the host and the device: the
 * device's sizes and member offsets (kernel args_layout) equal the host's. */
static void test_struct_arguments_share_layout(void **state)
{
    (void)state;
    rb_cl cl;
    tu_open_device(&cl);
    cl_program program = NULL;
    cl_kernel k = NULL;
    cl_mem out = NULL;
    int device[8], st = RB_OK;
    const int host[8] = {
        sizeof(rb_lattice_arg), offsetof(rb_lattice_arg, edge),
        sizeof(rb_camera_arg), offsetof(rb_camera_arg, pixel), offsetof(rb_camera_arg, height),
        sizeof(rb_march_arg), offsetof(rb_march_arg, bricks), offsetof(rb_march_arg, brick_size)};
    const size_t one = 1;
    if ((st = rb_cl_build(&cl, "filters.cl", "", &program)) ||
        (st = rb_cl_kernel(program, "args_layout", &k)) ||
        (st = rb_cl_buffer(&cl, CL_MEM_WRITE_ONLY, sizeof device, NULL, &out)) ||
        (st = rb_cl_args(k, RB_ARG(out))))
        goto cleanup;
    RB_CL_CHECK(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &one, NULL, 0, NULL, NULL));
    RB_CL_CHECK(clEnqueueReadBuffer(cl.queue, out, CL_TRUE, 0, sizeof device, device, 0, NULL,
                                    NULL));
    for (int i = 0; i < 8; i++) assert_int_equal(device[i], host[i]);
cleanup:
    assert_int_equal(st, RB_OK);
    if (out) clReleaseMemObject(out);
    if (k) clReleaseKernel(k);
    if (program) clReleaseProgram(program);
    rb_cl_close(&cl);
}

/* The peak microkernels' work-item i, as the host works it out: the closed form of the FMA
 * chains x <- a x + b (a^K x0 + b (1 - a^K) / (1 - a)), the sum of the samples at the generators'
 * addresses, the sum of 16 consecutive samples; the samples are the kernels' ramp. */
static double ramp(uint32_t i) { return (double)(i & 1023) / 1024; }

static double peak_expected(int which, uint32_t i)
{
    double sum = 0;
    if (which == RB_PEAK_FLOPS) {
        const double a = 0.999f, b = 0.5f, ak = pow(a, RB_PEAK_STEPS);
        for (int c = 0; c < 8; c++) sum += 16 * (ak * (i + c) + b * (1 - ak) / (1 - a));
    } else if (which == RB_PEAK_LOAD_CACHED) { /* 16-float blocks of 2^12 floats: 2^8 of them */
        uint32_t h = i * 2654435761u + 40503u;
        for (int k = 0; k < RB_PEAK_LOADS / 16; k++) {
            h = h * 1664525u + 1013904223u;
            for (uint32_t l = 0; l < 16; l++) sum += ramp(16 * (h >> 24) + l);
        }
    } else if (which == RB_PEAK_GATHER) {
        for (uint32_t lane = 0; lane < 16; lane++) {
            uint32_t h = i * 2654435761u + (lane + 1) * 40503u;
            for (int k = 0; k < RB_PEAK_LOADS / 16; k++) {
                h = h * 1664525u + 1013904223u;
                sum += ramp(h >> 16); /* 2^16 floats for a 40^3 volume */
            }
        }
    } else {
        for (uint32_t k = 0; k < RB_PEAK_STREAM; k++) sum += ramp(RB_PEAK_STREAM * i + k);
    }
    return sum;
}

/* Each microkernel did the work its operation count says: its first work-items' results equal
 * the host's (so no FMA or load was left out by the compiler), and the counts are those of
 * kernels/peak.h. */
static void test_peak_microkernels_do_their_counted_work(void **state)
{
    (void)state;
    rb_cl cl;
    tu_open_device(&cl);
    const double per_item[] = {RB_PEAK_FMAS, RB_PEAK_LOADS, 0, RB_PEAK_LOADS};
    for (int which = RB_PEAK_FLOPS; which <= RB_PEAK_LOAD_CACHED; which++) {
        rb_cl_job j;
        double operations, ms;
        float out[64];
        int st = RB_OK;
        assert_int_equal(rb_peak_prepare(&cl, which, 64000, &j, &operations), RB_OK);
        if (which != RB_PEAK_BANDWIDTH)
            assert_true(operations == per_item[which] * j.launches[0].global[0]);
        else /* the bytes read, and a sixteenth as many written */
            assert_true(operations == 4.0 * (RB_PEAK_STREAM + 1) * j.launches[0].global[0]);
        assert_int_equal(rb_cl_run_once(&cl, j.launches, j.nlaunches, &ms), RB_OK);
        RB_CL_CHECK(clEnqueueReadBuffer(cl.queue, j.result, CL_TRUE, 0, sizeof out, out, 0, NULL,
                                        NULL));
        for (uint32_t i = 0; i < 64; i++) {
            double want = peak_expected(which, i);
            if (fabs(out[i] - want) > 1e-5 * fabs(want) + 1e-6)
                fail_msg("peak %d, item %u: %.9g, want %.9g", which, i, out[i], want);
        }
    cleanup:
        assert_int_equal(st, RB_OK);
        rb_cl_job_release(&j);
    }
    rb_cl_close(&cl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_names),
        cmocka_unit_test(test_device_index_sources),
        cmocka_unit_test(test_missing_device_is_input_error),
        cmocka_unit_test(test_lists_at_least_one_device),
        cmocka_unit_test(test_failed_build_prints_log),
        cmocka_unit_test(test_kernels_build),
        cmocka_unit_test(test_buffer_beyond_device_limit_is_refused),
        cmocka_unit_test(test_struct_arguments_share_layout),
        cmocka_unit_test(test_peak_microkernels_do_their_counted_work),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
