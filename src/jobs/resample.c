#include "jobs/resample.h"

#include "common.h"
#include "catalogue/lattice.h"
#include "io/csv.h"
#include "kernels/reconstruct.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void rb_resample_size(const rb_resample_job *job, const int n[3], int size[3])
{
    for (int a = 0; a < 3; a++) {
        double end = floor((n[a] - 1 - job->offset[a]) * job->scale[a] + 1e-9) + 1;
        size[a] = job->size[a] ? job->size[a] : (end < 1 ? 1 : (int)end);
    }
}

static size_t count3(const int n[3]) { return (size_t)n[0] * n[1] * n[2]; }

typedef struct {
    rb_cl *cl;
    const rb_resample_job *job;
    int fp64;
    rb_cl_job *prepared; /* what the method sets up: program, kernels, buffers, launches */
} resample_ctx;

static size_t real_bytes(int fp64) { return fp64 ? sizeof(double) : sizeof(float); }

/* The taps of every output position along axis a: sample indices and weights (the edge mode
 * folded in), RB_TAPS = ceil(2r) per position, those past the span weighing 0; in the same
 * positions u = offset + j * step as resample_brute computes. */
static int axis_taps(const resample_ctx *c, int a, int m, cl_mem *index, cl_mem *weight)
{
    const rb_reconstruction *r = c->job->recon;
    const rb_filter *f = &r->kernel;
    int taps = (int)ceil(2 * f->radius), n = r->lattice.n[a], st;
    int *idx = malloc((size_t)m * taps * sizeof *idx);
    double *w = malloc((size_t)m * taps * sizeof *w), step = 1 / c->job->scale[a];
    if (!idx || !w) {
        rb_error("out of memory for the resampling weights");
        st = RB_ERR_RUNTIME;
    } else {
        for (int j = 0; j < m; j++) {
            rb_axis ax; /* the span's taps, as the host's reference weighs them */
            rb_axis_taps(f, c->job->offset[a] + j * step, n, r->edge, &ax);
            for (int t = 0; t < taps; t++) {
                idx[j * taps + t] = rb_clamp_index(ax.first + t, n);
                w[j * taps + t] = t < ax.count ? ax.w[t] : 0;
            }
        }
        st = rb_cl_buffer(c->cl, CL_MEM_READ_ONLY, (size_t)m * taps * sizeof(cl_int), idx, index);
        if (!st) st = rb_cl_real_buffer(c->cl, c->fp64, w, (size_t)m * taps, weight);
    }
    free(idx);
    free(w);
    return st;
}

/* Pass a (0, 1, 2) turns dims `in` into `in` with axis a resampled to m[a]. */
static int set_pass(cl_kernel k, cl_mem src, const int in[3], int a, const int m[3],
                    cl_mem index, cl_mem weight, cl_mem dst, rb_cl_launch *l)
{
    cl_int4 n = {{in[0], in[1], in[2], 0}};
    int st = rb_cl_args(k, RB_ARG(src), RB_ARG(n), RB_ARG(a), RB_ARG(m[a]), RB_ARG(index),
                        RB_ARG(weight), RB_ARG(dst));
    if (st) return st;
    *l = (rb_cl_launch){k, 3, {0}, {0}};
    for (int d = 0; d < 3; d++) l->global[d] = (size_t)(d == a ? m[d] : in[d]);
    return RB_OK;
}

/* x, then y, then z: volume -> (m0, n1, n2) -> (m0, m1, n2) -> (m0, m1, m2). The job's
 * buffers: the four volumes, then each pass's tap indices and weights. */
static int separable(resample_ctx *c, const int m[3])
{
    const rb_volume *v = &c->job->recon->lattice;
    rb_cl_job *j = c->prepared;
    cl_mem *buf[4] = {&j->buffers[0], &j->buffers[1], &j->buffers[2], &j->buffers[3]};
    int st = RB_OK, dims[4][3];
    size_t count = count3(v->n);
    double *samples = malloc(count * sizeof *samples);
    if (!samples) return rb_no_memory("the samples in double");
    for (size_t i = 0; i < count; i++) samples[i] = v->samples[i];
    for (int p = 0; p < 4; p++)
        for (int a = 0; a < 3; a++) dims[p][a] = a < p ? m[a] : v->n[a];
    st = rb_cl_real_buffer(c->cl, c->fp64, samples, count, buf[0]);
    free(samples);
    for (int p = 0; p < 3 && !st; p++) {
        cl_mem *index = &j->buffers[4 + 2 * p], *weight = &j->buffers[5 + 2 * p];
        if (!(st = rb_cl_kernel(j->program, "resample_axis", &j->kernels[p])) &&
            !(st = rb_cl_buffer(c->cl, CL_MEM_READ_WRITE, count3(dims[p + 1]) * real_bytes(c->fp64),
                                NULL, buf[p + 1])) &&
            !(st = axis_taps(c, p, m[p], index, weight)))
            st = set_pass(j->kernels[p], *buf[p], dims[p], p, m, *index, *weight, *buf[p + 1],
                          &j->launches[p]);
    }
    j->nlaunches = 3;
    j->result = *buf[3];
    return st;
}

/* The 3D reconstruction at every output point; params: offset x, y, z, then step x, y, z. */
static int brute_force(resample_ctx *c, const int m[3])
{
    const rb_resample_job *job = c->job;
    rb_cl_job *j = c->prepared;
    cl_mem *samples = &j->buffers[0], *words = &j->buffers[1], *params = &j->buffers[2],
           *result = &j->buffers[3];
    rb_lattice_arg lattice = rb_reconstruction_lattice(job->recon);
    cl_int4 mm = {{m[0], m[1], m[2], 0}};
    double place[6];
    for (int a = 0; a < 3; a++) place[a] = job->offset[a], place[3 + a] = 1 / job->scale[a];
    int st;
    if ((st = rb_cl_kernel(j->program, "resample_brute", &j->kernels[0])) ||
        (st = rb_reconstruction_upload(c->cl, job->recon, c->fp64, samples, words)) ||
        (st = rb_cl_real_buffer(c->cl, c->fp64, place, 6, params)) ||
        (st = rb_cl_buffer(c->cl, CL_MEM_READ_WRITE, count3(m) * real_bytes(c->fp64), NULL, result)))
        return st;
    j->launches[0] = (rb_cl_launch){j->kernels[0], 3, {(size_t)m[0], (size_t)m[1], (size_t)m[2]}, {0}};
    j->nlaunches = 1;
    j->result = *result;
    return rb_cl_args(j->kernels[0], RB_ARG(*samples), RB_ARG(lattice), RB_ARG(mm), RB_ARG(*params),
                      RB_ARG(*words), RB_ARG(*result));
}

int rb_resample_prepare(rb_cl *cl, const rb_resample_job *job, int method, rb_cl_job *j)
{
    int m[3], family = job->recon->filter.family;
    memset(j, 0, sizeof *j);
    if (rb_family_symmetry(family) == RB_BOX) {
        rb_error("%s reconstructs on the %s lattice: resample writes a cc lattice from a cc "
                 "volume (allowed: the cc families)", rb_family_name(family),
                 rb_lattice(rb_family_lattice(family))->name);
        return RB_ERR_INPUT;
    }
    if (method == RB_RESAMPLE_SEPARABLE && rb_family_symmetry(family) == RB_SPHERICAL) {
        rb_error("%s is spherical: it has no separable resampling, only brute force",
                 rb_family_name(family));
        return RB_ERR_INPUT;
    }
    const rb_filter *k = &job->recon->kernel;
    if (!rb_filter_weights_exact(k)) {
        char spec[256];
        rb_filter_format(&job->recon->filter, spec, sizeof spec);
        rb_error("'%s': the resampling passes weigh taps in double, not through the texture "
                 "unit's fetches; resample with weights=exact", spec);
        return RB_ERR_INPUT;
    }
    rb_resample_size(job, job->recon->volume->n, m);
    resample_ctx c = {cl, job, cl->fp64, j};
    char options[256];
    rb_filter_build_options(&job->recon->kernel, c.fp64, options, sizeof options);
    rb_cl_words_option(cl, &job->recon->kernel, c.fp64, options, sizeof options);
    int st = rb_cl_build(cl, "resample.cl", options, &j->program);
    if (!st) st = method == RB_RESAMPLE_SEPARABLE ? separable(&c, m) : brute_force(&c, m);
    if (st) rb_cl_job_release(j);
    return st;
}

int rb_resample_read(rb_cl *cl, const rb_resample_job *job, const rb_cl_job *j, float *out)
{
    int m[3];
    rb_resample_size(job, job->recon->volume->n, m);
    double *values = malloc(count3(m) * sizeof *values);
    if (!values) return rb_no_memory("the output samples");
    int st = rb_cl_read_reals(cl, cl->fp64, j->result, count3(m), values);
    for (size_t i = 0; !st && i < count3(m); i++) out[i] = (float)values[i];
    free(values);
    return st;
}

int rb_resample(rb_cl *cl, const rb_resample_job *job, int method, float *out)
{
    rb_cl_job j;
    int st = rb_resample_prepare(cl, job, method, &j);
    if (st) return st;
    if (!(st = rb_cl_job_run(cl, &j, NULL))) st = rb_resample_read(cl, job, &j, out);
    rb_cl_job_release(&j);
    return st;
}

int rb_resample_write_nrrd(const char *path, const rb_resample_job *job, const float *out)
{
    const rb_volume *v = job->recon->volume;
    char filter[256], volume[4200];
    int m[3];
    rb_output o = {0};
    rb_resample_size(job, job->recon->volume->n, m);
    rb_reconstruction_name(job->recon, filter, sizeof filter);
    rb_volume_format(v, volume, sizeof volume);
    if (rb_output_open(&o, path)) return RB_ERR_RUNTIME;
    fprintf(o.fp, "NRRD0004\n# reconbench resample: %s of %s\n", filter, volume);
    fprintf(o.fp, "# scale %.17g %.17g %.17g, offset %.17g %.17g %.17g (input samples)\n",
            job->scale[0], job->scale[1], job->scale[2], job->offset[0], job->offset[1],
            job->offset[2]);
    fprintf(o.fp, "type: float\ndimension: 3\nsizes: %d %d %d\n", m[0], m[1], m[2]);
    fprintf(o.fp, "spacings: %.17g %.17g %.17g\n", v->spacing[0] / job->scale[0],
            v->spacing[1] / job->scale[1], v->spacing[2] / job->scale[2]);
    fprintf(o.fp, "axis mins: %.17g %.17g %.17g\n", v->origin[0] + job->offset[0] * v->spacing[0],
            v->origin[1] + job->offset[1] * v->spacing[1], v->origin[2] + job->offset[2] * v->spacing[2]);
    fputs("centers: node node node\nendian: little\nencoding: raw\n\n", o.fp);
    size_t n = count3(m);
    for (size_t i = 0; i < n; i++) { /* little-endian whatever the host */
        uint32_t bits;
        memcpy(&bits, &out[i], 4);
        unsigned char b[4] = {(unsigned char)bits, (unsigned char)(bits >> 8),
                              (unsigned char)(bits >> 16), (unsigned char)(bits >> 24)};
        fwrite(b, 1, 4, o.fp);
    }
    int st = rb_output_commit(&o);
    if (o.fp) rb_output_abort(&o);
    return st;
}
