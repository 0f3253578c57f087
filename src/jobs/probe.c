#include "jobs/probe.h"

#include "io/columns.h"
#include "io/csv.h"
#include "rng.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

/* Largest probe in one launch: the kernel's point count is an int. */
#define MAX_POINTS (1u << 30)

/* The kernel of the job in the program, its arguments set: buffers are the samples and words
 * (not for the exact signal), the points and the results. */
static int probe_kernel(cl_program program, const rb_probe_job *job, int count, cl_mem *buffers,
                        cl_kernel *k)
{
    const rb_reconstruction *r = job->recon;
    cl_mem *samples = &buffers[0], *words = &buffers[1], *points = &buffers[2], *out = &buffers[3];
    int st;
    if (r->exact) {
        double p[2];
        int signal = rb_volume_signal(r->volume, p);
        float p0 = (float)p[0], p1 = (float)p[1];
        if ((st = rb_cl_kernel(program, "probe_exact", k))) return st;
        return rb_cl_args(*k, RB_ARG(signal), RB_ARG(p0), RB_ARG(p1), RB_ARG(*points),
                          RB_ARG(*out), RB_ARG(count));
    }
    rb_lattice_arg lattice = rb_reconstruction_lattice(r);
    if ((st = rb_cl_kernel(program, job->value_only ? "probe_value" : "probe", k))) return st;
    return rb_cl_args(*k, RB_ARG(*samples), RB_ARG(lattice), RB_ARG(*words), RB_ARG(*points),
                      RB_ARG(*out), RB_ARG(count));
}

/* Whether the job's kernels (and their bound kernels) take sixteen points a work-item as the
 * lanes of a vector (kernels/reconstruct.h: separable filters), not one point and a row of taps
 * as the vector (spherical ones, whose rows of taps a ball cuts). */
static int points_as_lanes(const rb_probe_job *job)
{
    const int *n = job->recon->volume->n;
    return !job->recon->exact && rb_family_symmetry(job->recon->kernel.family) == RB_SEPARABLE &&
           !rb_filter_texture(&job->recon->kernel) && /* one point a work-item, its fetches */
           (double)n[0] * n[1] * n[2] <= INT_MAX; /* its sample indices are int lanes */
}

/* The border: beyond the farthest tap from a position rb_point_first keeps (2r + 2 below the
 * lattice, 2r + 1 above it). */
static int padding(const rb_probe_job *job) { return (int)rb_filter_axis_taps(&job->recon->kernel) + 3; }

/* Whether the points-as-lanes kernels read the samples inside a border that holds the edge
 * mode's (zeros, or the edge samples repeated), so that no tap's index is clamped or its
 * weight masked and each point's taps lie at one address plus fixed offsets, as a C loop over
 * a padded lattice has them: float samples of one volume (not the stored integers, whose 0 is
 * not a sample of 0, nor the lattice gradient's four volumes). The results are the same to the
 * bit (a masked weight times a sample, or a weight times a border's 0). */
static int padded(const rb_probe_job *job)
{
    const rb_reconstruction *r = job->recon;
    double m = 1;
    for (int a = 0; a < 3; a++) m *= r->lattice.n[a] + 2.0 * padding(job);
    return points_as_lanes(job) && !r->stored_bits && r->gradient != RB_GRADIENT_LATTICE &&
           m <= INT_MAX; /* its indices are int lanes */
}

/* The samples inside that border, x fastest. */
static float *pad_samples(const rb_probe_job *job, size_t *count)
{
    const rb_volume *v = &job->recon->lattice;
    int p = padding(job), m[3];
    for (int a = 0; a < 3; a++) m[a] = v->n[a] + 2 * p;
    *count = (size_t)m[0] * m[1] * m[2];
    float *out = malloc(*count * sizeof *out);
    if (!out) return NULL;
    size_t at = 0;
    for (int k = 0; k < m[2]; k++)
        for (int j = 0; j < m[1]; j++)
            for (int i = 0; i < m[0]; i++) {
                int q[3] = {i - p, j - p, k - p}, outside = 0;
                for (int a = 0; a < 3; a++) {
                    outside |= q[a] < 0 || q[a] >= v->n[a];
                    q[a] = q[a] < 0 ? 0 : (q[a] >= v->n[a] ? v->n[a] - 1 : q[a]);
                }
                out[at++] = outside && job->recon->edge == RB_EDGE_ZERO
                                ? 0
                                : v->samples[((size_t)q[2] * v->n[1] + q[1]) * v->n[0] + q[0]];
            }
    return out;
}

/* The program: the kernel filter's family, or a bound's variant of it (the same kernels built
 * without loads or without arithmetic). */
static void probe_options(const rb_cl *cl, const rb_probe_job *job, char *options, size_t size)
{
    const rb_reconstruction *r = job->recon;
    snprintf(options, size, "-cl-single-precision-constant");
    if (r->exact) return;
    rb_reconstruction_build_options(r, cl, 0, options, size);
    static const char *const bound_options[] = {
        [RB_BOUND_LOADS] = " -DRB_LOADS_ONLY", [RB_BOUND_ARITHMETIC] = " -DRB_NO_LOADS",
        [RB_BOUND_ROW_LOADS] = " -DRB_LOADS_ONLY -DRB_LOADS_ROWS"};
    if (job->bound) strncat(options, bound_options[job->bound], size - strlen(options) - 1);
    if (points_as_lanes(job)) strncat(options, " -DRB_POINT_LANES", size - strlen(options) - 1);
    if (padded(job)) {
        size_t used = strlen(options);
        snprintf(options + used, size - used, " -DRB_PADDED=%d", padding(job));
    }
    if (job->general) strncat(options, " -DRB_GENERAL_WEIGHTS", size - strlen(options) - 1);
}

/* Floats per point in the results: the value, or the value and the gradient. */
static int per_point(const rb_probe_job *job)
{
    return !job->recon->exact && (job->value_only || job->bound == RB_BOUND_LOADS ||
                                  job->bound == RB_BOUND_ROW_LOADS) ? 1 : 4;
}

/* The padded samples and the kernel filter's words, as rb_reconstruction_upload uploads the
 * samples themselves. */
static int upload_padded(rb_cl *cl, const rb_probe_job *job, cl_mem *samples, cl_mem *words)
{
    size_t count;
    float *pad = pad_samples(job, &count);
    if (!pad) return rb_no_memory("the padded samples");
    int st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, count * sizeof(float), pad, samples);
    free(pad);
    return st ? st : rb_cl_filter_buffer(cl, &job->recon->kernel, 0, words);
}

int rb_probe_prepare(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                     rb_cl_job *j)
{
    const rb_reconstruction *r = job->recon;
    int st = RB_OK;
    char options[512];
    memset(j, 0, sizeof *j);
    if (count == 0) return RB_OK;
    if (job->bound && !r->exact && rb_filter_texture(&r->kernel)) {
        rb_error("the bound kernels (probe-loads, probe-arith) are the software filters': the "
                 "texture unit's loads and arithmetic cannot be split");
        return RB_ERR_INPUT;
    }
    if (count > MAX_POINTS) {
        rb_error("too many points: %zu (at most %u in one probe)", count, MAX_POINTS);
        return RB_ERR_INPUT;
    }
    float *pts = malloc(count * 3 * sizeof(float));
    if (!pts) return rb_no_memory("the points");
    for (size_t i = 0; i < 3 * count; i++) pts[i] = (float)xyz[i];
    probe_options(cl, job, options, sizeof options);
    cl_mem *b = j->buffers; /* samples, words, points, results: as probe_kernel takes them */
    /* work-groups of 64 work-items, a point each or sixteen */
    const size_t items = points_as_lanes(job) ? (count + 15) / 16 : count, local = 64;
    if ((st = rb_cl_build(cl, "probe.cl", options, &j->program)) ||
        (!r->exact && (st = padded(job) ? upload_padded(cl, job, &b[0], &b[1])
                                        : rb_reconstruction_upload(cl, r, 0, &b[0], &b[1]))) ||
        (st = rb_cl_buffer(cl, CL_MEM_READ_ONLY, count * 3 * sizeof(float), pts, &b[2])) ||
        (st = rb_cl_buffer(cl, CL_MEM_WRITE_ONLY, count * per_point(job) * sizeof(float), NULL,
                           &b[3])) ||
        (st = probe_kernel(j->program, job, (int)count, b, &j->kernels[0])) ||
        (st = rb_cl_launch_sized(cl, j->kernels[0], 1, &items, &local, &j->launches[0])))
        rb_cl_job_release(j);
    else
        j->nlaunches = 1, j->result = b[3];
    free(pts);
    return st;
}

int rb_probe_read(rb_cl *cl, const rb_probe_job *job, const rb_cl_job *j, size_t count,
                  float *out)
{
    int st = RB_OK;
    if (count == 0) return RB_OK;
    RB_CL_CHECK(clEnqueueReadBuffer(cl->queue, j->result, CL_TRUE, 0,
                                    count * per_point(job) * sizeof(float), out, 0, NULL, NULL));
cleanup:
    return st;
}

int rb_probe_device(rb_cl *cl, const rb_probe_job *job, const double *xyz, size_t count,
                    float *out)
{
    rb_cl_job j;
    int st = rb_probe_prepare(cl, job, xyz, count, &j);
    if (st || count == 0) return st;
    if (!(st = rb_cl_job_run(cl, &j, NULL))) st = rb_probe_read(cl, job, &j, count, out);
    rb_cl_job_release(&j);
    return st;
}

void rb_probe_host(const rb_probe_job *job, const double *xyz, size_t count, double *out)
{
    const rb_reconstruction *r = job->recon;
    for (size_t i = 0; i < count; i++) {
        const double *p = xyz + 3 * i;
        double *o = out + 4 * i;
        o[0] = r->exact ? rb_volume_truth(r->volume, p[0], p[1], p[2], o + 1)
                        : rb_reconstruction_at(r, p, o + 1);
    }
}

void rb_probe_write(FILE *fp, const double *xyz, size_t count, const float *out)
{
    rb_columns_write_header(fp, RB_TABLE_PROBE);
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

rb_probe_counts rb_probe_operations(const rb_filter *kernel, int value_only)
{
    /* a lattice family's taps: every coset's ceil(2r)^3 */
    double n = (double)rb_filter_axis_taps(kernel), taps = (double)rb_filter_taps(kernel);
    double ops[2];
    rb_filter_tap_operations(kernel, ops);
    double weight = ops[!value_only];
    rb_probe_counts c = {taps, taps / n, (3 + (value_only ? 1 : 4)) * sizeof(float), 0};
    if (rb_family_symmetry(kernel->family) != RB_SEPARABLE)
        c.operations = taps * (weight + (value_only ? 1 : 4));
    else
        c.operations = 3 * n * weight + (value_only ? taps + n * n + n : 2 * taps + 3 * n * n + 4 * n);
    return c;
}

double *rb_probe_random_points(size_t count, unsigned long long seed)
{
    double *xyz = malloc(count * 3 * sizeof(double));
    rb_rng rng = {seed};
    if (xyz)
        for (size_t i = 0; i < 3 * count; i++) xyz[i] = rb_rng_uniform(&rng, -1, 1);
    return xyz;
}
