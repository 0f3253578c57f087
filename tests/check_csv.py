#!/usr/bin/env python3
"""Every CSV reconbench writes, read back by an independent RFC 4180 reader (Python's csv):
the header of SPEC §8, the same number of fields in every row, numbers that parse, filter
specs with commas intact, each row labelled with the name its filter was given by; and a
locale with ',' decimals changes nothing. The timings come from a run with a peak job and the
OpenMP baseline (bench/baseline-omp, the second argument) in its rounds, so its rows and its
empty fields (none: no reference for a peak) are read back too."""
import csv
import io
import os
import subprocess
import sys
import tempfile

BINARY, BASELINE = sys.argv[1], sys.argv[2]

SCHEMAS = {
    "metrics": "filter,label,family,radius,taps,smoothing,postaliasing,ripple_postaliasing,overshoot,ripple_100,ripple_110,ripple_111,order",
    "quality": "filter,label,volume,rms_error,max_error,grad_angle_mean_deg,grad_angle_p95_deg,image_rms,mask_mismatch,gradient,storage,bits_per_sample",
    "timings": "filter,label,job,device,width,height,evaluations,runs,median_ms,min_ms,max_ms,ns_per_eval,"
               "ci_low_ms,ci_high_ms,rounds,reference,relative_cost,relative_ci_low,relative_ci_high,"
               "host,implementation,loads_per_eval,bytes_per_eval,operations_per_eval,versus_kernel,"
               "versus_kernel_ci_low,versus_kernel_ci_high",
    "probe": "x,y,z,value,grad_x,grad_y,grad_z",
    "profiles": "filter,label,symmetry,x,value,derivative",
    "lattice": "filter,label,n,spacing,rms_error,max_error,grad_rms_error,grad_max_error,storage,bits_per_sample",
}
TEXT_COLUMNS = {"filter", "label", "family", "volume", "gradient", "storage", "job", "device", "symmetry", "implementation", "reference",
                "host"}
# numbers that a row may leave empty: none to give (a peak has no reference, a kernel no
# kernel to compare with, only the probe has operation counts)
MAY_BE_EMPTY = {"order", "relative_cost", "relative_ci_low", "relative_ci_high", "loads_per_eval", "bytes_per_eval",
                "operations_per_eval", "versus_kernel", "versus_kernel_ci_low", "versus_kernel_ci_high"}

RUNS = {
    "metrics": ["metrics", "--filter", "cubic:B=0.5,C=0.85", "--filter", "w3sinc:r=3", "--sweep", "table1"],
    "quality": ["quality", "--filter", "catmull-rom", "--filter", "gauss:sigma=0.6,r=2",
                "--points", "2000", "--surface-points", "200", "--size", "32x32"],
    "timings": ["time", "--filter", "tent", "--filter", "cubic:B=0,C=1", "--job", "probe",
                "--job", "peak-gather", "--baseline", BASELINE, "--points", "4096", "--target-ms", "1"],
    "probe": ["probe", "--filter", "bspline", "--random", "50"],
    "profiles": ["profile", "--filter", "passband:n=5,fm=0.3", "--filter", "w3sinc:r=3"],
    "lattice": ["lattice", "--filter", "cubic:B=0,C=1", "--filter", "cubic-prefiltered",
                "--sizes", "20:24:4", "--points", "1000"],
}
# filters whose canonical spec holds a comma, and so must come back quoted and whole
COMMA_SPECS = {"metrics": "cubic:B=0.5,C=0.85", "quality": "gauss:sigma=0.6,r=2",
               "timings": "cubic:B=0,C=1", "profiles": "passband:n=5,fm=0.3,offsets=64",
               "lattice": "cubic:B=0,C=1"}



def run(args, env=None):
    out = subprocess.run([BINARY] + args, capture_output=True, env=env, check=False)
    if out.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {out.returncode}: {out.stderr.decode()}")
    return out.stdout.decode("utf-8")


def sweep_labels(name):
    """The labels a run's sweep gives its rows: the metrics run's --sweep table1 labels its rows
    with the specs of the paper's Table 1, as `metrics --table1` lists them."""
    if name != "metrics":
        return set()
    return {r["filter"] for r in csv.DictReader(io.StringIO(run(["metrics", "--table1"])))}


def check(name, text):
    assert text.endswith("\n") and "\r" not in text, f"{name}: lines must end in LF"
    rows = list(csv.reader(io.StringIO(text), strict=True))
    header = rows[0]
    assert ",".join(header) == SCHEMAS[name], f"{name}: header {header}"
    assert len(rows) > 1, f"{name}: no rows"
    for row in rows[1:]:
        assert len(row) == len(header), f"{name}: {len(row)} fields in {row}"
        for key, value in zip(header, row):
            if key not in TEXT_COLUMNS and not (key in MAY_BE_EMPTY and value == ""):
                float(value)  # raises on anything that is not a number
    if name == "timings":  # the baseline's rows and the peak's, beside the kernels'
        implementations = {r[header.index("implementation")] for r in rows[1:]}
        assert implementations == {"opencl", "openmp", "openmp-float"}, implementations
        assert any(r[2] == "peak-gather" and r[0] == r[1] == "" for r in rows[1:]), "timings: no peak row"
    if name in COMMA_SPECS:
        assert any(r[0] == COMMA_SPECS[name] for r in rows[1:]), f"{name}: spec with commas lost"
    if "filter" in header:  # each row's label is the --filter text it came from
        given = {a for k, a in zip(RUNS[name], RUNS[name][1:]) if k == "--filter"}
        labels = {r[1] for r in rows[1:] if r[0]}
        assert given <= labels, f"{name}: labels {labels} lack some of {given}"
        assert labels - given <= sweep_labels(name), f"{name}: labels {labels - given}"
    return rows


def comma_locale():
    locales = subprocess.run(["locale", "-a"], capture_output=True, text=True).stdout.split()
    for want in ("de_DE.utf8", "de_DE.UTF-8", "fr_FR.utf8", "nl_NL.utf8"):
        if want in locales:
            return want
    return None


def main():
    outputs = {}
    for name, args in RUNS.items():
        outputs[name] = check(name, run(args))
        print(f"{name}: {len(outputs[name]) - 1} rows read back")
    loc = comma_locale()
    if loc is None:
        print("no locale with ',' decimals installed (locale -a): locale check not run")
        return
    env = dict(os.environ, LC_ALL=loc)
    for name in ("metrics", "probe"):
        again = check(name, run(RUNS[name], env))
        assert again == outputs[name], f"{name}: output changed under LC_ALL={loc}"
    print(f"LC_ALL={loc}: metrics and probe unchanged")


if __name__ == "__main__":
    main()
