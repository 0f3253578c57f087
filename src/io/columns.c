#include "io/columns.h"

#include "common.h"
#include "io/csv.h"

#include <string.h>

/* One column name: its unit ("" for none) and what it means, in every table that has it. */
typedef struct {
    const char *name, *unit, *meaning;
} column;

static const column dictionary[] = {
    /* keys */
    {"filter", "", "the filter's canonical spec (`family:key=value,...`, every parameter): the "
                   "same text in every file, the key a join uses; `exact` is the true signal"},
    {"label", "", "the name the study gave the filter (an alias such as `mitchell`, the `--filter` "
                  "text as typed); the canonical spec when it was given none"},
    {"sweep", "", "the `metrics` job the row came from: a `--sweep` name, `filter` (`--filter`) or "
                  "`match-trilinear`; a filter in two sweeps has one row in each (same values)"},
    {"series", "", "the `reconbench time` run the row came from (in a study: its line number "
                   "in the study file): rows are compared and ratios taken only within one series"},
    {"job", "", "what was timed: `probe` (value and gradient at random points), `probe-value`, "
                "`render`, `resample`, a bound kernel or a peak microkernel (`reconbench time --help`)"},
    {"volume", "", "the volume spec (`ml:n=40,...` the paper's signal on a 40^3 lattice)"},
    {"family", "", "the filter's family in the catalogue (`reconbench list`)"},
    {"device", "", "the OpenCL device (platform, driver), or `host CPU` for a baseline"},
    {"host", "", "the machine's host name"},
    {"implementation", "", "`opencl` (the kernels), or a baseline program's implementation "
                           "(`openmp`, `openmp-float`, `scipy-VERSION`)"},
    {"gradient", "", "how the gradient was computed: `exact` (the filter's derivative), "
                     "`central` (central differences of the reconstruction), `lattice` "
                     "(reconstructed central differences of the samples)"},
    {"storage", "", "how the samples were stored before reconstruction: `f32`, `u16`, `u8`, "
                    "`zfp-rate=R`, `zfp-precision=P`, `zfp-accuracy=A`"},
    {"symmetry", "", "`separable` (the profile is the weight along one axis) or `spherical` "
                     "(the radial profile)"},
    {"reference", "", "the filter the row's relative cost is taken against, timed in the same "
                      "rounds (usually `tent`)"},
    /* the filter */
    {"radius", "samples", "half the side of the cube that holds the filter's support"},
    {"taps", "samples", "samples a reconstruction reads at one point"},
    {"order", "", "approximation order L from the transform (Strang-Fix): the error falls as "
                  "spacing^L; empty where none was found"},
    /* metrics */
    {"smoothing", "", "S = 1 - integral over the Nyquist cube of |h^|^2 (paper section 5)"},
    {"postaliasing", "", "P = integral of h^2 - integral over the Nyquist cube of |h^|^2 "
                         "(energy that leaks from the alias spectra)"},
    {"ripple_postaliasing", "", "P with the leakage near the lattice points of the frequency domain "
                                "weighted more (the paper's section 8.1)"},
    {"overshoot", "", "largest value of a unit step reconstructed, minus 1 (paper section 5)"},
    {"ripple_100", "", "|h^| at the frequency-domain lattice point (1,0,0): sample-frequency ripple"},
    {"ripple_110", "", "|h^| at (1,1,0)"},
    {"ripple_111", "", "|h^| at (1,1,1)"},
    {"smoothing_paper", "", "S as printed in the paper's Table 1 (its digits, as text)"},
    {"smoothing_diff", "", "smoothing - smoothing_paper"},
    {"postaliasing_paper", "", "P as printed in the paper's Table 1 (its digits, as text)"},
    {"postaliasing_diff", "", "postaliasing - postaliasing_paper"},
    {"agrees_to_printed_digits", "", "`yes` where ours rounds to the printed digits, else `no`"},
    /* errors against the true signal */
    {"rms_error", "", "RMS of reconstructed - true value at seeded points of the interior box "
                      "(the signal spans 0..1)"},
    {"max_error", "", "largest |reconstructed - true value| at the same points"},
    {"grad_angle_mean_deg", "degrees", "mean angle between the reconstructed and the true "
                                       "gradient at points on the true isosurface (a zero "
                                       "gradient counts 180); empty where it is zero at every "
                                       "point (no direction to measure)"},
    {"grad_angle_p95_deg", "degrees", "95th percentile of that angle"},
    {"grad_rms_error", "1/world unit", "RMS of |reconstructed - true gradient| at the value points"},
    {"grad_max_error", "1/world unit", "largest |reconstructed - true gradient| there"},
    {"image_rms", "grey levels (0..255)", "RMS difference of the render against the true "
                                          "signal's, over pixels whose true hit is in the interior box"},
    {"mask_mismatch", "fraction", "of those pixels, the fraction hit by one render and missed by "
                                  "the other"},
    {"n", "samples", "samples per axis of the ml lattice (of each coset on bcc and fcc)"},
    {"spacing", "world units", "distance between neighbouring samples of a coset (2/n)"},
    {"lattice", "", "the sampling lattice: cc, bcc (2 cosets) or fcc (4 cosets)"},
    {"samples", "samples", "samples of the volume, every coset's (n^3 times the cosets)"},
    {"bits_per_sample", "bits", "stored size of the samples over their count"},
    {"total_bits", "bits", "stored size of the whole lattice (an integer)"},
    /* profiles and probes */
    {"x", "samples (profiles); world units (probe)", "position"},
    {"y", "world units", "position"},
    {"z", "world units", "position"},
    {"value", "", "the reconstruction (probe) or the normalised profile h(x) (profiles)"},
    {"derivative", "1/sample", "dh/dx of the profile"},
    {"grad_x", "1/world unit", "the reconstruction's gradient, x component"},
    {"grad_y", "1/world unit", "y component"},
    {"grad_z", "1/world unit", "z component"},
    /* timings */
    {"points", "points", "points a probe job evaluates per run; empty for other jobs"},
    {"width", "pixels", "a render's width; empty for other jobs"},
    {"height", "pixels", "a render's height; empty for other jobs"},
    {"evaluations", "", "what a run does, counted: points (probe), rays (render), output samples "
                        "(resample), operations (peaks)"},
    {"rounds", "", "interleaved rounds timed (every entry of the series once a round)"},
    {"median_ms", "ms", "median kernel time of a run over the rounds"},
    {"min_ms", "ms", "fastest run"},
    {"max_ms", "ms", "slowest run"},
    {"ms_ci_low", "ms", "95 % confidence interval of median_ms, lower end"},
    {"ms_ci_high", "ms", "its upper end"},
    {"ns_per_eval", "ns", "median_ms per evaluation (a point, a ray, an output sample, an operation)"},
    {"ns_ci_low", "ns", "95 % interval of ns_per_eval, lower end"},
    {"ns_ci_high", "ns", "its upper end"},
    {"relative_cost", "× reference", "median over the rounds of this entry's time over the "
                                     "reference's time of the same job in the same round"},
    {"relative_ci_low", "× reference", "95 % interval of relative_cost, lower end"},
    {"relative_ci_high", "× reference", "its upper end"},
    {"loads_per_eval", "loads", "samples a probe point must load at the least"},
    {"rows_per_eval", "rows", "rows of taps contiguous along x a probe point loads: each at least "
                              "one fresh cache line"},
    {"bytes_per_eval", "bytes", "bytes a probe point must move in and out at the least"},
    {"operations_per_eval", "operations", "arithmetic a probe point must do at the least, "
                                          "counted from the filter's formulas"},
    {"kernel_speedup", "×", "on a baseline's row: how many times faster the OpenCL kernel of the "
                            "same (filter, job) ran than this baseline (median of per-round ratios)"},
    {"kernel_speedup_ci_low", "×", "95 % interval of kernel_speedup, lower end"},
    {"kernel_speedup_ci_high", "×", "its upper end"},
    /* summary.csv (bench/report.py) */
    {"probe_series", "", "the series of the filter's probe timings"},
    {"probe_ns_per_eval", "ns", "probe (value and gradient) ns a point, from probe_series"},
    {"probe_ns_ci_low", "ns", "its 95 % interval, lower end"},
    {"probe_ns_ci_high", "ns", "its upper end"},
    {"probe_relative_cost", "× tent", "probe cost relative to the tent in the same rounds"},
    {"probe_relative_ci_low", "× tent", "its 95 % interval, lower end"},
    {"probe_relative_ci_high", "× tent", "its upper end"},
    {"probe_value_ns_per_eval", "ns", "probe-value (value only) ns a point, same series"},
    {"render_series", "", "the series of the filter's render timing"},
    {"render_width", "pixels", "size of that render"},
    {"render_height", "pixels", "size of that render"},
    {"render_us_per_ray", "µs", "render time per ray (pixel), from render_series"},
    {"render_us_ci_low", "µs", "its 95 % interval, lower end"},
    {"render_us_ci_high", "µs", "its upper end"},
    {"render_relative_cost", "× tent", "render cost relative to the tent in the same rounds"},
    {"render_relative_ci_low", "× tent", "its 95 % interval, lower end"},
    {"render_relative_ci_high", "× tent", "its upper end"},
    {"lattice_value_order", "", "order of accuracy fitted to lattice.csv's value errors "
                                "(slope of log error against log spacing)"},
    {"lattice_gradient_order", "", "the same for the gradient errors"},
    /* perf.csv (bench/report.py) */
    {"openmp_ns_per_eval", "ns", "the plain OpenMP loop over the double reconstruction "
                                 "(bench/baseline_omp.c)"},
    {"speedup_vs_openmp", "×", "how many times faster the kernel is than openmp (median of "
                               "per-round ratios)"},
    {"speedup_vs_openmp_ci_low", "×", "its 95 % interval, lower end"},
    {"speedup_vs_openmp_ci_high", "×", "its upper end"},
    {"openmp_float_ns_per_eval", "ns", "the like-for-like float OpenMP loop specialised per "
                                       "family (bench/baseline_omp.c)"},
    {"speedup_vs_openmp_float", "×", "how many times faster the kernel is than openmp-float"},
    {"speedup_vs_openmp_float_ci_low", "×", "its 95 % interval, lower end"},
    {"speedup_vs_openmp_float_ci_high", "×", "its upper end"},
    {"scipy_ns_per_eval", "ns", "scipy.ndimage.map_coordinates on one thread "
                                "(bench/baseline_scipy.py)"},
    {"speedup_vs_scipy", "×", "how many times faster the kernel is than scipy"},
    {"speedup_vs_scipy_ci_low", "×", "its 95 % interval, lower end"},
    {"speedup_vs_scipy_ci_high", "×", "its upper end"},
    {"loads_bound_ns_per_eval", "ns", "the probe-loads kernel: the job's loads alone"},
    {"arith_bound_ns_per_eval", "ns", "the probe-arith (or probe-value-arith) kernel: the job's "
                                      "arithmetic alone"},
    {"binding_bound", "", "the slower of those two: `loads` or `arithmetic`"},
    {"fraction_of_bound", "", "that bound kernel's time over the job's"},
    {"physical_bound_ns_per_eval", "ns", "the largest of loads at the peak-load-cached rate, "
                                         "rows at the peak-gather rate, bytes at the "
                                         "peak-bandwidth rate, operations at the peak-flops rate"},
    {"physical_binding", "", "which of those four binds: `loads`, `rows`, `stream` or "
                             "`arithmetic`"},
    {"fraction_of_physical_bound", "", "physical bound over the job's time"},
    /* run.csv */
    {"key", "", "what the run records: date, git_commit, device, cpu, wall_s, budget_s, ..."},
    {"value", "", "its value"},
    /* run-lines.csv */
    {"line", "", "a line of the study as written (its comment dropped)"},
    {"wall_s", "s", "the seconds the line's job took (one done before and skipped: its earlier "
                    "run's)"},
};

/* NULL-terminated column lists, one a table. */
#define FILTER_KEY "filter", "label"
#define TIMING_COST "median_ms", "min_ms", "max_ms", "ms_ci_low", "ms_ci_high", "ns_per_eval", \
                    "ns_ci_low", "ns_ci_high"
static const char *const metrics_cols[] = {
    FILTER_KEY, "sweep", "family", "radius", "taps", "smoothing", "postaliasing",
    "ripple_postaliasing", "overshoot", "ripple_100", "ripple_110", "ripple_111", "order", NULL};
static const char *const table1_cols[] = {
    FILTER_KEY, "radius", "smoothing_paper", "smoothing", "smoothing_diff", "postaliasing_paper",
    "postaliasing", "postaliasing_diff", "agrees_to_printed_digits", NULL};
static const char *const quality_cols[] = {
    FILTER_KEY, "volume", "gradient", "storage", "bits_per_sample", "rms_error", "max_error",
    "grad_angle_mean_deg", "grad_angle_p95_deg", "image_rms", "mask_mismatch", NULL};
static const char *const timings_cols[] = {
    FILTER_KEY, "series", "job", "volume", "device", "host", "implementation", "points", "width",
    "height", "evaluations", "rounds", TIMING_COST, "reference", "relative_cost",
    "relative_ci_low", "relative_ci_high", "loads_per_eval", "rows_per_eval", "bytes_per_eval",
    "operations_per_eval", "kernel_speedup", "kernel_speedup_ci_low", "kernel_speedup_ci_high",
    NULL};
static const char *const profiles_cols[] = {FILTER_KEY, "symmetry", "x", "value", "derivative",
                                            NULL};
static const char *const lattice_cols[] = {
    FILTER_KEY, "n", "spacing", "storage", "bits_per_sample", "rms_error", "max_error",
    "grad_rms_error", "grad_max_error", "grad_angle_mean_deg", "grad_angle_p95_deg", "lattice",
    "samples", NULL};
static const char *const precision_cols[] = {
    FILTER_KEY, "n", "storage", "bits_per_sample", "total_bits", "rms_error", "max_error",
    "grad_rms_error", "grad_angle_mean_deg", "image_rms", NULL};
static const char *const probe_cols[] = {"x", "y", "z", "value", "grad_x", "grad_y", "grad_z",
                                         NULL};
static const char *const summary_cols[] = {
    FILTER_KEY, "family", "radius", "taps", "order", "smoothing", "postaliasing",
    "ripple_postaliasing", "overshoot", "ripple_100", "rms_error", "max_error",
    "grad_angle_mean_deg", "grad_angle_p95_deg", "image_rms", "mask_mismatch", "probe_series",
    "probe_ns_per_eval", "probe_ns_ci_low", "probe_ns_ci_high", "probe_relative_cost",
    "probe_relative_ci_low", "probe_relative_ci_high", "probe_value_ns_per_eval",
    "render_series", "render_width", "render_height", "render_us_per_ray", "render_us_ci_low",
    "render_us_ci_high", "render_relative_cost", "render_relative_ci_low",
    "render_relative_ci_high", "lattice_value_order", "lattice_gradient_order", NULL};
static const char *const perf_cols[] = {
    FILTER_KEY, "job", "device", "points", "rounds", "ns_per_eval", "ns_ci_low", "ns_ci_high",
    "openmp_ns_per_eval", "speedup_vs_openmp", "speedup_vs_openmp_ci_low",
    "speedup_vs_openmp_ci_high", "openmp_float_ns_per_eval", "speedup_vs_openmp_float",
    "speedup_vs_openmp_float_ci_low", "speedup_vs_openmp_float_ci_high", "scipy_ns_per_eval",
    "speedup_vs_scipy", "speedup_vs_scipy_ci_low", "speedup_vs_scipy_ci_high",
    "loads_bound_ns_per_eval", "arith_bound_ns_per_eval", "binding_bound", "fraction_of_bound",
    "loads_per_eval", "rows_per_eval", "bytes_per_eval", "operations_per_eval", "physical_bound_ns_per_eval",
    "physical_binding", "fraction_of_physical_bound", NULL};
static const char *const resample_cols[] = {FILTER_KEY, "series", "job", "radius", "rounds",
                                            "ns_per_eval", "ns_ci_low", "ns_ci_high", NULL};
static const char *const run_cols[] = {"key", "value", NULL};
static const char *const run_lines_cols[] = {"line", "wall_s", NULL};

typedef struct {
    const char *file, *writer, *about;
    const char *const *columns;
} table_def;

static const table_def tables[RB_TABLE_COUNT] = {
    [RB_TABLE_METRICS] = {"metrics.csv", "reconbench metrics",
                          "the paper's metrics of each filter, from its transform", metrics_cols},
    [RB_TABLE_TABLE1] = {"table1.csv", "reconbench metrics --table1",
                         "the paper's Table 1 beside ours", table1_cols},
    [RB_TABLE_QUALITY] = {"quality.csv", "reconbench quality",
                          "each reconstruction's error against the true signal", quality_cols},
    [RB_TABLE_TIMINGS] = {"timings.csv", "reconbench time",
                          "kernel times in interleaved rounds (perf-timings.csv: the same "
                          "columns, the performance run)", timings_cols},
    [RB_TABLE_PROFILES] = {"profiles.csv", "reconbench profile",
                           "the filters' 1D profiles and derivatives", profiles_cols},
    [RB_TABLE_LATTICE] = {"lattice.csv", "reconbench lattice",
                          "error against the true signal as the lattice gets sparser", lattice_cols},
    [RB_TABLE_PRECISION] = {"precision.csv", "reconbench precision",
                            "error against stored bits, by lattice, storage and filter",
                            precision_cols},
    [RB_TABLE_PROBE] = {"probe output", "reconbench probe",
                        "the reconstruction at given points (not in results/)", probe_cols},
    [RB_TABLE_SUMMARY] = {"summary.csv", "bench/report.py",
                          "one row per filter of quality.csv: metrics, errors and costs side by "
                          "side", summary_cols},
    [RB_TABLE_PERF] = {"perf.csv", "bench/report.py",
                       "the probe kernels against the baselines and the machine's bounds "
                       "(from perf-timings.csv)", perf_cols},
    [RB_TABLE_RESAMPLE] = {"resample.csv", "bench/report.py",
                           "separable and brute-force resampling against radius (from "
                           "timings.csv)", resample_cols},
    [RB_TABLE_RUN] = {"run.csv", "reconbench bench", "where and how the study ran", run_cols},
    [RB_TABLE_RUN_LINES] = {"run-lines.csv", "reconbench bench",
                            "what each line of the study took (the next run's estimates)",
                            run_lines_cols},
};

static const column *lookup(const char *name)
{
    for (size_t i = 0; i < RB_COUNT(dictionary); i++)
        if (strcmp(dictionary[i].name, name) == 0) return &dictionary[i];
    return NULL;
}

void rb_columns_write_header(FILE *fp, rb_table table)
{
    for (const char *const *c = tables[table].columns; *c; c++)
        fprintf(fp, "%s%s", c == tables[table].columns ? "" : ",", *c);
    fputc('\n', fp);
}

void rb_columns_write_csv(FILE *fp)
{
    fputs("file,column,unit,meaning\n", fp);
    for (int t = 0; t < RB_TABLE_COUNT; t++)
        for (const char *const *c = tables[t].columns; *c; c++) {
            const column *d = lookup(*c);
            rb_csv_field(fp, tables[t].file);
            fputc(',', fp);
            rb_csv_field(fp, *c);
            fputc(',', fp);
            rb_csv_field(fp, d ? d->unit : "");
            fputc(',', fp);
            rb_csv_field(fp, d ? d->meaning : "");
            fputc('\n', fp);
        }
}

/* A Markdown cell: '|' would end it. */
static void cell(FILE *fp, const char *text)
{
    for (; *text; text++) {
        if (*text == '|') fputc('\\', fp);
        fputc(*text, fp);
    }
}

void rb_columns_write_markdown(FILE *fp)
{
    fputs("# The CSV columns\n\n"
          "Generated by `reconbench columns --markdown` from the schema every writer takes its "
          "header from (src/io/columns.c); do not edit.\n\n"
          "Every file: RFC 4180 (fields holding a comma or quote are quoted), UTF-8, LF line ends, "
          "a header row, '.' decimals whatever the locale. Numbers are the shortest text that reads "
          "back as the exact value written (a whole number without a decimal point or exponent), "
          "and a number bench/report.py computes is first rounded to 12 significant digits "
          "(a fitted order to 3 decimals); counts are integers. **An empty cell means no value**: the quantity does not apply to "
          "that row or was not measured for it. Per-filter tables start with `filter,label`: join "
          "on `filter`, show `label`.\n",
          fp);
    for (int t = 0; t < RB_TABLE_COUNT; t++) {
        fprintf(fp, "\n## %s\n\n%s; written by `%s`.\n\n| column | unit | meaning |\n|---|---|---|\n",
                tables[t].file, tables[t].about, tables[t].writer);
        for (const char *const *c = tables[t].columns; *c; c++) {
            const column *d = lookup(*c);
            fprintf(fp, "| `%s` | ", *c);
            cell(fp, d ? d->unit : "");
            fputs(" | ", fp);
            cell(fp, d ? d->meaning : "");
            fputs(" |\n", fp);
        }
    }
}
