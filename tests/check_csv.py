#!/usr/bin/env python3
"""Every CSV reconbench writes, read back by an independent RFC 4180 reader (Python's csv):
the header of the schema (`reconbench columns`, every column with a meaning), the same number
of fields in every row, numbers that parse, in their shortest exact text (counts as integers),
filter specs with commas intact, each row labelled with the name its filter was given by, one
row a filter and sweep; and a locale with ',' decimals changes nothing. The timings come from a run with a peak job and the
OpenMP baseline (bench/baseline-omp, the second argument) in its rounds, so its rows and its
empty fields (none: no reference for a peak) are read back too."""
import csv
import io
import os
import subprocess
import sys
import tempfile

BINARY, BASELINE = sys.argv[1], sys.argv[2]

# the tables reconbench writes, by their file in `reconbench columns`
FILES = {"metrics": "metrics.csv", "table1": "table1.csv", "quality": "quality.csv",
         "timings": "timings.csv", "probe": "probe output", "profiles": "profiles.csv",
         "lattice": "lattice.csv"}
TEXT_COLUMNS = {"filter", "label", "sweep", "series", "family", "volume", "gradient", "storage", "job",
                "device", "symmetry", "implementation", "reference", "host", "smoothing_paper",
                "postaliasing_paper", "agrees_to_printed_digits", "lattice"}
# numbers that a row may leave empty: none to give (a peak has no reference, a kernel no
# kernel to compare with, only the probe has operation counts and points, a render a size)
MAY_BE_EMPTY = {"order", "relative_cost", "relative_ci_low", "relative_ci_high", "loads_per_eval",
                "rows_per_eval", "bytes_per_eval", "operations_per_eval", "kernel_speedup", "kernel_speedup_ci_low",
                "kernel_speedup_ci_high", "points", "width", "height"}
# counts: whole numbers, written as integers
INTEGER_COLUMNS = {"taps", "n", "points", "width", "height", "evaluations", "rounds", "total_bits",
                   "samples"}


def schema():
    """{file: [(column, unit, meaning)]} as `reconbench columns` prints it."""
    out = {}
    for r in csv.DictReader(io.StringIO(run(["columns"]))):
        out.setdefault(r["file"], []).append((r["column"], r["unit"], r["meaning"]))
    return out


def shortest(text):
    """Whether a number's text is as short as its exact value allows: no longer than Python's
    repr (the shortest round-trip digits) or, for a whole number, its integer text."""
    x = float(text)
    forms = [repr(x)]
    if x.is_integer() and abs(x) < 1e17:
        forms.append(str(int(x)))
    return float(text) == x and len(text) <= min(len(f) for f in forms)


RUNS = {
    "metrics": ["metrics", "--filter", "cubic:B=0.5,C=0.85", "--filter", "w3sinc:r=3", "--sweep", "table1"],
    "table1": ["metrics", "--table1"],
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


def check(name, text, columns):
    assert text.endswith("\n") and "\r" not in text, f"{name}: lines must end in LF"
    rows = list(csv.reader(io.StringIO(text), strict=True))
    header = rows[0]
    assert header == [c for c, _, _ in columns], f"{name}: header {header}"
    assert all(meaning for _, _, meaning in columns), f"{name}: a column without a meaning"
    assert len(set(header)) == len(header), f"{name}: a column twice in {header}"
    if "filter" in header:
        assert header[:2] == ["filter", "label"], f"{name}: filter,label must come first"
    assert len(rows) > 1, f"{name}: no rows"
    for row in rows[1:]:
        assert len(row) == len(header), f"{name}: {len(row)} fields in {row}"
        for key, value in zip(header, row):
            if key in TEXT_COLUMNS or (key in MAY_BE_EMPTY and value == ""):
                continue
            assert value.lower() not in ("nan", "inf", "-inf"), f"{name}: {key} = {value}"
            if name != "probe":  # the probe writes floats, shortest as floats
                assert shortest(value), f"{name}: {key} = {value} is not its shortest text"
            if key in INTEGER_COLUMNS:
                assert value.lstrip("-").isdigit(), f"{name}: the count {key} = {value}"
    if name == "timings":  # the baseline's rows and the peak's, beside the kernels'
        implementations = {r[header.index("implementation")] for r in rows[1:]}
        assert implementations == {"opencl", "openmp", "openmp-float"}, implementations
        job = header.index("job")
        assert any(r[job] == "peak-gather" and r[0] == r[1] == "" for r in rows[1:]), "timings: no peak row"
    if name in COMMA_SPECS:
        assert any(r[0] == COMMA_SPECS[name] for r in rows[1:]), f"{name}: spec with commas lost"
    if "label" in header and name != "table1":  # each row's label is the --filter text it came from
        given = {a for k, a in zip(RUNS[name], RUNS[name][1:]) if k == "--filter"}
        labels = {r[1] for r in rows[1:] if r[0]}
        assert given <= labels, f"{name}: labels {labels} lack some of {given}"
        assert labels - given <= sweep_labels(name), f"{name}: labels {labels - given}"
    if name == "metrics":  # a filter once a sweep
        keys = [(r[0], r[header.index("sweep")]) for r in rows[1:]]
        assert len(keys) == len(set(keys)), f"{name}: a (filter, sweep) twice"
    return rows


def comma_locale():
    locales = subprocess.run(["locale", "-a"], capture_output=True, text=True).stdout.split()
    for want in ("de_DE.utf8", "de_DE.UTF-8", "fr_FR.utf8", "nl_NL.utf8"):
        if want in locales:
            return want
    return None


def main():
    outputs, columns = {}, schema()
    for name, args in RUNS.items():
        outputs[name] = check(name, run(args), columns[FILES[name]])
        print(f"{name}: {len(outputs[name]) - 1} rows read back")
    loc = comma_locale()
    if loc is None:
        print("no locale with ',' decimals installed (locale -a): locale check not run")
        return
    env = dict(os.environ, LC_ALL=loc)
    for name in ("metrics", "probe"):
        again = check(name, run(RUNS[name], env), columns[FILES[name]])
        assert again == outputs[name], f"{name}: output changed under LC_ALL={loc}"
    print(f"LC_ALL={loc}: metrics and probe unchanged")


if __name__ == "__main__":
    main()
