#include "probe.h"

#include "csv.h"
#include "prefilter.h"
#include "rng.h"

#include <stdlib.h>
#include <string.h>

/* Largest probe in one launch: the kernel's point count is an int. */
#define MAX_POINTS (1u << 30)

static int set_reconstruct_args(rb_cl *cl, cl_kernel k, const rb_probe_job *job,
                                cl_mem *samples, cl_mem *words)
{
    const rb_volume *v = job->volume;
    cl_float4 origin = {{0}}, inv = {{0}};
    for (int a = 0; a < 3; a++) {
        origin.s[a] = (float)v->origin[a];
        inv.s[a] = (float)(1 / v->spacing[a]);
    }
    if (rb_cl_buffer(cl, CL_MEM_READ_ONLY, rb_volume_count(v) * sizeof(float), v->samples,
                     samples) ||
        rb_cl_filter_buffer(cl, job->filter, 0, words))
        return RB_ERR_RUNTIME;
    if (rb_cl_arg(k, 0, sizeof(cl_mem), samples) || rb_cl_arg(k, 1, sizeof(int), &v->n[0]) ||
        rb_cl_arg(k, 2, sizeof(int), &v->n[1]) || rb_cl_arg(k, 3, sizeof(int), &v->n[2]) ||
        rb_cl_arg(k, 4, sizeof(int), &job->edge) || rb_cl_arg(k, 5, sizeof(cl_mem), words) ||
        rb_cl_arg(k, 6, sizeof origin, &origin) || rb_cl_arg(k, 7, sizeof inv, &inv))
        return RB_ERR_RUNTIME;
    return RB_OK;
}

static int set_exact_args(cl_kernel k, const rb_volume *v)
{
    double p[2];
    int signal = rb_volume_signal(v, p);
    float p0 = (float)p[0], p1 = (float)p[1];
    if (rb_cl_arg(k, 0, sizeof signal, &signal) || rb_cl_arg(k, 1, sizeof p0, &p0) ||
        rb_cl_arg(k, 2, sizeof p1, &p1))
        return RB_ERR_RUNTIME;
    return RB_OK;
}

/* Work-groups of 64 points (or the kernel's limit), the range rounded up to whole groups:
 * the kernels ignore work-items past the count. */
static int run_timed(rb_cl *cl, cl_kernel k, size_t count, rb_runs *runs, double *ms)
{
    size_t local = 64, limit = 0;
    if (rb_cl_group_limit(cl, k, &limit)) return RB_ERR_RUNTIME;
    if (limit < local) local = limit;
    size_t global = (count + local - 1) / local * local;
    return rb_cl_run_timed(cl, k, 1, &global, &local, runs, ms);
}

static int probe_device(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                        float *out, rb_runs *runs, double *ms)
{
    int one = job->filter && (job->value_only || job->bound == RB_BOUND_LOADS);
    int st = RB_OK, n = (int)count, per_point = one ? 1 : 4;
    cl_program program = NULL;
    cl_kernel k = NULL;
    cl_mem samples = NULL, words = NULL, points = NULL, results = NULL;
    float *pts = NULL;
    char options[256] = "-cl-single-precision-constant";
    if (count == 0) return RB_OK;
    if (count > MAX_POINTS) {
        rb_error("too many points: %zu (at most %u in one probe)", count, MAX_POINTS);
        return RB_ERR_INPUT;
    }
    if (!(pts = malloc(count * 3 * sizeof(float)))) {
        rb_error("out of memory for %zu points", count);
        return RB_ERR_RUNTIME;
    }
    for (size_t i = 0; i < 3 * count; i++) pts[i] = (float)xyz[i];
    if (job->filter) rb_filter_build_options(job->filter, 0, options, sizeof options);
    if (job->bound) /* the bound kernels: the same kernels, built without loads or arithmetic */
        strncat(options, job->bound == RB_BOUND_LOADS ? " -DRB_LOADS_ONLY" : " -DRB_NO_LOADS", 32);
    if ((st = rb_cl_build(cl, "probe.cl", options, &program)) ||
        (st = rb_cl_kernel(program, !job->filter ? "probe_exact"
                                    : job->value_only ? "probe_value" : "probe", &k)))
        goto cleanup;
    st = job->filter ? set_reconstruct_args(cl, k, job, &samples, &words)
                     : set_exact_args(k, job->volume);
    cl_uint next = job->filter ? 8 : 3;
    if (st || (st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, count * 3 * sizeof(float), pts, &points)) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, count * per_point * sizeof(float), NULL,
                           &results)) ||
        (st = rb_cl_arg(k, next, sizeof points, &points)) ||
        (st = rb_cl_arg(k, next + 1, sizeof results, &results)) ||
        (st = rb_cl_arg(k, next + 2, sizeof n, &n)) || (st = run_timed(cl, k, count, runs, ms)))
        goto cleanup;
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, results, CL_TRUE, 0,
                                    count * per_point * sizeof(float), out, 0, NULL, NULL));
cleanup:
    if (results) clReleaseMemObject(results);
    if (points) clReleaseMemObject(points);
    if (words) clReleaseMemObject(words);
    if (samples) clReleaseMemObject(samples);
    if (k) clReleaseKernel(k);
    if (program) clReleaseProgram(program);
    free(pts);
    return st;
}

/* The job as the kernels run it: a prefiltered family's filter and coefficients. */
int rb_probe_device(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                    float *out, rb_runs *runs, double *ms)
{
    rb_reconstruction r;
    rb_probe_job as = *job;
    if (!job->filter) return probe_device(cl, job, xyz, count, out, runs, ms);
    int st = rb_reconstruction_make(job->filter, job->volume, &r);
    if (st) return st;
    as.filter = &r.filter, as.volume = &r.volume;
    st = probe_device(cl, &as, xyz, count, out, runs, ms);
    rb_reconstruction_release(&r);
    return st;
}

static void probe_host(const rb_probe_job *job, const double *xyz, size_t count, double *out)
{
    const rb_volume *v = job->volume;
    for (size_t i = 0; i < count; i++) {
        const double *p = xyz + 3 * i;
        double *o = out + 4 * i;
        if (!job->filter) {
            o[0] = rb_volume_truth(v, p[0], p[1], p[2], o + 1);
            continue;
        }
        double u[3];
        for (int a = 0; a < 3; a++) u[a] = (p[a] - v->origin[a]) / v->spacing[a];
        o[0] = rb_reconstruct(job->filter, v->samples, v->n[0], v->n[1], v->n[2], job->edge, u[0],
                              u[1], u[2], o + 1);
        for (int a = 0; a < 3; a++) o[1 + a] /= v->spacing[a];
    }
}

int rb_probe_host(const rb_probe_job *job, const double *xyz, size_t count, double *out)
{
    rb_reconstruction r;
    rb_probe_job as = *job;
    if (!job->filter) return probe_host(job, xyz, count, out), RB_OK;
    int st = rb_reconstruction_make(job->filter, job->volume, &r);
    if (st) return st;
    as.filter = &r.filter, as.volume = &r.volume;
    probe_host(&as, xyz, count, out);
    rb_reconstruction_release(&r);
    return RB_OK;
}

void rb_probe_write(FILE *fp, const double *xyz, size_t count, const float *out)
{
    fputs("x,y,z,value,grad_x,grad_y,grad_z\n", fp);
    for (size_t i = 0; i < count; i++) {
        for (int a = 0; a < 3; a++) {
            rb_csv_number(fp, xyz[3 * i + a]);
            fputc(',', fp);
        }
        for (int c = 0; c < 4; c++) {
            rb_csv_float(fp, out[4 * i + c]);
            fputc(c < 3 ? ',' : '\n', fp);
        }
    }
}

double *rb_probe_random_points(size_t count, unsigned long long seed)
{
    double *xyz = malloc(count * 3 * sizeof(double));
    rb_rng rng = {seed};
    if (xyz)
        for (size_t i = 0; i < 3 * count; i++) xyz[i] = rb_rng_uniform(&rng, -1, 1);
    return xyz;
}
