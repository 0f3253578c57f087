/* The OpenMP baseline (issue 8, SPEC §11): the probe job — value, or value and gradient, at
 * the same seeded random points of the same ml volume as `reconbench time --job probe` — as
 * the straightforward C loop a user would write: the shared host reconstruction
 * (kernels/reconstruct.h, double) over the points, `#pragma omp parallel for`, built with
 * gcc -O3 -march=native -fopenmp. A warm-up, then --runs timed runs (wall clock); CSV
 * filter,job,implementation,threads,points,runs,median_ms,ns_per_eval. */
#include "common.h"
#include "io/csv.h"
#include "catalogue/catalogue.h"
#include "kernels/reconstruct.h"
#include "jobs/probe.h"
#include "jobs/reconstruction.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void probe(const rb_reconstruction *r, const double *xyz, long n, int value_only,
                  float *out)
{
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; i++) {
        double g[3];
        out[4 * i] = (float)rb_reconstruction_at(r, xyz + 3 * i, value_only ? NULL : g);
        if (!value_only)
            for (int a = 0; a < 3; a++) out[4 * i + 1 + a] = (float)g[a];
    }
}

static int compare(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_ms(const rb_reconstruction *r, const double *xyz, long n, int value_only,
                        float *out, int runs)
{
    double ms[64];
    probe(r, xyz, n, value_only, out); /* warm-up */
    for (int run = 0; run < runs; run++) {
        double t0 = omp_get_wtime();
        probe(r, xyz, n, value_only, out);
        ms[run] = (omp_get_wtime() - t0) * 1e3;
    }
    qsort(ms, (size_t)runs, sizeof *ms, compare);
    return runs % 2 ? ms[runs / 2] : (ms[runs / 2 - 1] + ms[runs / 2]) / 2;
}

/* usage: baseline-omp [--runs R] FILTER@POINTS... -o FILE */
int main(int argc, char **argv)
{
    const char *output = NULL;
    int runs = 3, st = RB_OK;
    rb_output o = {0};
    rb_volume v;
    if (rb_volume_parse("ml", &v) || rb_volume_load(&v)) return RB_ERR_INPUT;
    for (int i = 1; i < argc && !st; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) output = argv[++i];
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) runs = atoi(argv[++i]);
    }
    if (runs < 1 || runs > 64) {
        rb_error("--runs must be from 1 to 64");
        return RB_ERR_INPUT;
    }
    if (rb_output_open(&o, output)) return RB_ERR_RUNTIME;
    fputs("filter,job,implementation,threads,points,runs,median_ms,ns_per_eval\n", o.fp);
    for (int i = 1; i < argc && !st; i++) {
        if (argv[i][0] == '-') { i++; continue; }
        char spec[256], *colon = strrchr(argv[i], '@');
        long n = colon ? atol(colon + 1) : 0;
        if (!colon || n < 1 || (size_t)(colon - argv[i]) >= sizeof spec) {
            rb_error("'%s': give FILTER@POINTS, e.g. bspline@1048576", argv[i]);
            st = RB_ERR_INPUT;
            break;
        }
        memcpy(spec, argv[i], (size_t)(colon - argv[i]));
        spec[colon - argv[i]] = '\0';
        rb_filter f;
        rb_reconstruction r = {0};
        double *xyz = rb_probe_random_points((size_t)n, 1);
        float *out = malloc((size_t)n * 4 * sizeof(float));
        if ((st = rb_filter_parse(spec, &f)) || !xyz || !out) {
            if (!st) rb_error("out of memory for %ld points", n), st = RB_ERR_RUNTIME;
        } else if (!(st = rb_reconstruction_make(&r, &v, &f, RB_EDGE_ZERO))) {
            char name[256];
            rb_filter_format(&f, name, sizeof name);
            for (int value_only = 0; value_only < 2; value_only++) {
                double ms = median_ms(&r, xyz, n, value_only, out, runs);
                rb_csv_field(o.fp, name);
                fprintf(o.fp, ",%s,openmp,%d,%ld,%d,", value_only ? "probe-value" : "probe",
                        omp_get_max_threads(), n, runs);
                rb_csv_number(o.fp, ms);
                fputc(',', o.fp);
                rb_csv_number(o.fp, ms * 1e6 / n);
                fputc('\n', o.fp);
                fprintf(stderr, "baseline-omp: %s %s %.1f ns/eval\n", name,
                        value_only ? "probe-value" : "probe", ms * 1e6 / n);
            }
        }
        rb_reconstruction_release(&r);
        free(xyz);
        free(out);
    }
    st = st ? st : rb_output_commit(&o);
    if (o.fp) rb_output_abort(&o);
    rb_volume_free(&v);
    return st;
}
