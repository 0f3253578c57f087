#!/usr/bin/env python3
"""bench/report.py: (1) on a small study that names its filters by alias, summary.csv keeps each
filter's canonical spec and adds the label the study line gave it, and the README's tables and
the job CSVs print the label; (2) on the committed results/, it writes the committed
summary.csv, perf.csv and resample.csv (cell by cell, numbers within a stated tolerance: their
last digits are numpy's, which depend on the CPU), and COLUMNS.md, results/README.md and
README.md's generated blocks byte for byte; the numbers report.py computes are written at 12
significant digits, fitted orders at 3 decimals; (3) the committed answers (cheapest per target with ties, most accurate per cost class,
the Pareto front) recomputed here from summary.csv. Runs report.py under build/venv's Python.

usage: check_report.py RECONBENCH BUILD_DIR"""
import csv
import io
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import Counter

from venv_python import venv_python

BINARY, BUILD = sys.argv[1], sys.argv[2]
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
REPORT = os.path.join(ROOT, "bench", "report.py")
RESULTS = os.path.join(ROOT, "results")
# what report.py writes into a results folder, beside README.md (the plots aside: PNG bytes)
GENERATED = ("summary.csv", "perf.csv", "resample.csv", "COLUMNS.md")
MITCHELL = "cubic:B=0.3333333333333333,C=0.3333333333333333"
# canonical spec -> the name the study gives it
NAMES = {MITCHELL: "mitchell", "tent": "trilinear", "cubic:B=0,C=0.5": "catmull-rom",
         "cubic:B=0.5,C=0.85": "cubic:B=.5,C=.85"}
STUDY = f"""metrics --filter mitchell --filter trilinear --filter catmull-rom --filter cubic:B=.5,C=.85
quality --filter mitchell --filter trilinear --filter catmull-rom --filter cubic:B=.5,C=.85 --points 2000 --surface-points 200 --size 32x32
time --job probe --filter mitchell --filter trilinear --filter catmull-rom --filter cubic:B=.5,C=.85 --points 4096 --runs 3 --target-ms 1
"""


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def check_labels(python):
    """A study that names its filters by alias: the labels in every table, summary.csv and README."""
    with tempfile.TemporaryDirectory() as tmp:
        study, out = os.path.join(tmp, "study.txt"), os.path.join(tmp, "results")
        with open(study, "w") as f:
            f.write(STUDY)
        subprocess.run([BINARY, "bench", study, "-o", out], check=True, capture_output=True)
        for table in ("metrics.csv", "quality.csv", "timings.csv"):
            labels = {r["filter"]: r["label"] for r in rows(os.path.join(out, table))}
            assert labels == NAMES, f"{table}: labels {labels}"
        subprocess.run([python, REPORT, out, "--reconbench", BINARY], check=True, capture_output=True)
        summary = rows(os.path.join(out, "summary.csv"))
        assert list(summary[0])[:2] == ["filter", "label"], list(summary[0])
        assert {r["filter"]: r["label"] for r in summary} == NAMES, summary
        with open(os.path.join(out, "README.md"), encoding="utf-8") as f:
            readme = f.read()
        for name in NAMES.values():
            assert f"| `{name}` |" in readme, f"README.md: no table row for {name}"
        assert MITCHELL not in readme, "README.md prints the canonical spec, not the label"
        print(f"{len(NAMES)} filters: labels in metrics, quality, timings, summary.csv and README.md")


# How far a number report.py writes here may be from the committed one: it computes them in
# numpy, whose kernels dispatch on the CPU's features (AVX-512 or AVX2 give other last bits,
# ~1e-14 relative), and rounds them to 12 significant digits, where such a difference can still
# move the last digit (up to 1e-11 relative). Far above both, far below any change a reader sees.
REL_TOL = 1e-9
INTEGER = re.compile(r"-?[0-9]+")


def number(text):
    """The number a cell's text reads as, or None for text."""
    try:
        return float(text)
    except ValueError:
        return None


def first_difference(mine, committed):
    """Where two CSV texts differ, as a sentence, or None: the same header, rows and text cells,
    integers exactly, other numbers within REL_TOL."""
    a, b = (list(csv.reader(io.StringIO(t), strict=True)) for t in (mine, committed))
    if a[0] != b[0]:
        return f"header {a[0]} against {b[0]}"
    if len(a) != len(b):
        return f"{len(a) - 1} rows against {len(b) - 1}"
    for i, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=2):
        if len(ra) != len(rb):
            return f"line {i} ({ra[0] if ra else ''}): {len(ra)} cells against {len(rb)}"
        for column, x, y in zip(a[0], ra, rb):
            if x == y:
                continue
            u, v = number(x), number(y)
            close = u is not None and v is not None and not (INTEGER.fullmatch(x) and INTEGER.fullmatch(y)) \
                and math.isclose(u, v, rel_tol=REL_TOL)
            if not close:
                return f"line {i} ({ra[0]}), column {column}: report.py writes {x!r}, committed {y!r}"
    return None


def check_committed(python):
    """report.py on a copy of the committed results/ writes the committed generated files, and
    README.md's generated blocks as committed: nothing in them was typed by hand or went stale.
    CSVs cell by cell (first_difference); Markdown, written from rounded numbers, byte for byte."""
    with tempfile.TemporaryDirectory() as tmp:
        out, readme = os.path.join(tmp, "results"), os.path.join(tmp, "README.md")
        shutil.copytree(RESULTS, out)
        shutil.copy(os.path.join(ROOT, "README.md"), readme)
        subprocess.run([python, REPORT, out, "--reconbench", BINARY, "--readme", readme],
                       check=True, capture_output=True)
        for name in GENERATED + ("README.md",):
            with open(os.path.join(out, name), encoding="utf-8", newline="") as a, \
                    open(os.path.join(RESULTS, name), encoding="utf-8", newline="") as b:
                mine, committed = a.read(), b.read()
            if name.endswith(".csv"):
                where = first_difference(mine, committed)
                assert where is None, f"results/{name} is not what report.py writes from results/: {where}"
            else:
                assert mine == committed, f"results/{name} is not what report.py writes from results/"
        with open(readme, "rb") as a, open(os.path.join(ROOT, "README.md"), "rb") as b:
            assert a.read() == b.read(), "README.md's generated blocks are not what report.py writes"
    print(f"results/: {', '.join(GENERATED)} as report.py writes them (numbers within {REL_TOL:g}), "
          "results/README.md and README.md's blocks byte for byte")


def table_after(text, heading):
    """The rows (lists of cells) of the first Markdown table after the heading line."""
    lines = text[text.index(heading):].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    out = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        out.append([c.strip() for c in line.strip("|").split("|")])
    return out


def series_rows(summary, prefix):
    """The summary rows of the series most of them were timed in for prefix (probe, render)."""
    counts = Counter(r[f"{prefix}_series"] for r in summary if r[f"{prefix}_series"])
    series = counts.most_common(1)[0][0]
    return [r for r in summary if r[f"{prefix}_series"] == series]


def expected_cheapest(summary, key, target, prefix):
    """Recomputed here: the cheapest by relative cost of the rows meeting the target in one series,
    then every row whose 95 % interval overlaps it, cheaper medians first."""
    cost, lo, hi = (f"{prefix}_{k}" for k in ("relative_cost", "relative_ci_low", "relative_ci_high"))
    ok = [r for r in series_rows(summary, prefix) if r[key] and float(r[key]) <= target and r[cost]]
    if not ok:
        return "none timed reaches it"
    ok.sort(key=lambda r: float(r[cost]))
    best = ok[0]
    ties = [r for r in ok[1:] if float(r[lo]) <= float(best[hi]) and float(best[lo]) <= float(r[hi])]
    text = f"`{best['label']}`"
    return text + (" (tie: " + ", ".join(f"`{r['label']}`" for r in ties) + ")" if ties else "")


def check_answers():
    """Every "cheapest" and "most accurate" cell and the Pareto front of the committed
    results/README.md, recomputed from results/summary.csv by this test's own code."""
    summary = rows(os.path.join(RESULTS, "summary.csv"))
    with open(os.path.join(RESULTS, "README.md"), encoding="utf-8") as f:
        text = f.read()
    answers = table_after(text, "## Which filter should I use?")
    targets = [("rms_error", t) for t in (0.03, 0.01, 0.003, 0.001)] + \
              [("grad_angle_mean_deg", t) for t in (30, 20, 15, 10)]
    assert len(answers) == len(targets), answers
    for (key, target), row in zip(targets, answers):
        assert row[1] == expected_cheapest(summary, key, target, "probe"), (key, target, row)
        assert row[3] == expected_cheapest(summary, key, target, "render"), (key, target, row)
    classes = table_after(text, "The most accurate filter of each cost class")
    for limit, row in zip((8, 64, 216, 1000), classes):
        inside = [r for r in summary if r["taps"] and float(r["taps"]) <= limit]
        for key, cell in (("rms_error", row[1]), ("grad_angle_mean_deg", row[3])):
            best = min((r for r in inside if r[key]), key=lambda r: float(r[key]))
            assert cell == f"`{best['label']}`", (limit, key, cell)
    quality = rows(os.path.join(RESULTS, "quality.csv"))
    label = {r["filter"]: r["label"] for r in summary}
    for row in table_after(text, "Which gradient should I compute?"):
        angles = {r["gradient"]: float(r["grad_angle_mean_deg"]) for r in quality
                  if f"`{label.get(r['filter'])}`" == row[0] and r["grad_angle_mean_deg"]}
        assert row[4] == min(angles, key=angles.get), (row, angles)
    # the front's one rule (docs/method.md): out only where another has a lower error and a cost
    # interval ending at or below where this one's begins
    timed = sorted((r for r in series_rows(summary, "probe") if r["rms_error"]),
                   key=lambda r: (float(r["probe_relative_cost"]), float(r["rms_error"])))
    front = [f"`{r['label']}`" for r in timed
             if not any(float(q["rms_error"]) < float(r["rms_error"]) and
                        float(q["probe_relative_ci_high"]) <= float(r["probe_relative_ci_low"]) for q in timed)]
    shown = [row[0] for row in table_after(text, "## The Pareto front of cost against error")]
    assert shown == front, (shown, front)
    print(f"results/README.md: {2 * len(targets)} cheapest, {2 * len(classes)} most accurate, the "
          f"gradient methods' most accurate and the {len(front)}-member Pareto front recomputed")


# the key that makes a row unique in each committed table
KEYS = {"metrics.csv": ("filter", "sweep"), "table1.csv": ("filter",),
        "quality.csv": ("filter", "gradient", "storage"), "summary.csv": ("filter",),
        "timings.csv": ("series", "filter", "job", "implementation"),
        "perf-timings.csv": ("series", "filter", "job", "implementation"),
        "perf.csv": ("filter", "job"), "resample.csv": ("filter", "job"),
        "lattice.csv": ("filter", "n", "storage"), "precision.csv": ("filter", "n", "storage"),
        "profiles.csv": ("filter", "x"), "run.csv": ("key",)}
COUNTS = {"taps", "n", "points", "width", "height", "evaluations", "rounds", "total_bits",
          "render_width", "render_height"}


def schema():
    out = subprocess.run([BINARY, "columns"], capture_output=True, text=True, check=True).stdout
    tables = {}
    for r in csv.DictReader(io.StringIO(out)):
        tables.setdefault(r["file"], []).append(r["column"])
    tables["perf-timings.csv"] = tables["timings.csv"]
    return tables


def check_committed_csvs():
    """Every committed CSV: the schema's header, unique keys, numbers in their shortest exact
    text (counts integers) that read back as written, one canonical spec a filter across files."""
    tables, specs = schema(), {}
    for name, key in KEYS.items():
        with open(os.path.join(RESULTS, name), newline="", encoding="utf-8") as f:
            table = list(csv.reader(f, strict=True))
        assert table[0] == tables[name], f"results/{name}: header {table[0]}"
        body = [dict(zip(table[0], r)) for r in table[1:]]
        keys = [tuple(r[k] for k in key) for r in body]
        assert len(keys) == len(set(keys)), f"results/{name}: a key {key} twice"
        for r in body:
            for column, text in r.items():
                if column in ("filter", "label", "key", "value") or column.endswith("_paper") \
                        or number(text) is None:  # the paper's digits are text, as printed
                    continue
                x = float(text)
                assert math.isfinite(x), f"results/{name}: {column} = {text}"
                forms = [repr(x)] + ([str(int(x))] if x.is_integer() and abs(x) < 1e16 else [])
                assert len(text) <= min(map(len, forms)), f"results/{name}: {column} = {text} not shortest"
                if column in COUNTS:
                    assert text.isdigit(), f"results/{name}: the count {column} = {text}"
        specs[name] = {r["filter"] for r in body if r.get("filter")}
    for other in ("summary.csv", "metrics.csv", "quality.csv"):  # a join on filter finds perf's
        missing = specs["perf.csv"] - specs[other]
        assert not missing, f"results/perf.csv: filters not in {other} (a join fails): {missing}"
    print(f"results/: {len(KEYS)} CSVs with the schema's headers, unique keys, shortest numbers, joinable specs")


# The columns report.py computes (the rest it copies from the program's tables), by file: the
# most significant digits, or decimal places, it writes of them.
DERIVED = {"summary.csv": {"render_us_per_ray": 12, "render_us_ci_low": 12, "render_us_ci_high": 12,
                           "lattice_value_order": "3 decimals", "lattice_gradient_order": "3 decimals"},
           "perf.csv": dict.fromkeys([f"speedup_vs_{b}{end}" for b in ("openmp", "openmp_float", "scipy")
                                      for end in ("", "_ci_low", "_ci_high")] +
                                     ["loads_bound_ns_per_eval", "arith_bound_ns_per_eval",
                                      "fraction_of_bound", "physical_bound_ns_per_eval",
                                      "fraction_of_physical_bound"], 12)}


def significant_digits(text):
    """The significant digits of a number's text (1.2300e-05: 5; 0.001: 1; 120: 2)."""
    mantissa = re.split("[eE]", text.lstrip("-"))[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits if "." in mantissa else digits.rstrip("0")) or 1


def check_derived_precision():
    """The numbers report.py computed are at their stated precision in the committed files, and
    every such column holds some."""
    seen = 0
    for name, columns in DERIVED.items():
        table = rows(os.path.join(RESULTS, name))
        for column, limit in columns.items():
            assert any(r[column] for r in table), f"results/{name}: no {column} at all"
        for r in table:
            for column, limit in columns.items():
                text = r[column]
                if not text:
                    continue
                seen += 1
                if limit == "3 decimals":
                    assert float(text) == round(float(text), 3), f"results/{name}: {column} = {text}"
                else:
                    assert significant_digits(text) <= limit, f"results/{name}: {column} = {text}"
    assert seen, "no computed number in the committed results"
    print(f"results/: {seen} numbers report.py computed, at 12 significant digits (orders at 3 decimals)")


def main():
    python = venv_python(BUILD)
    if python is None:
        sys.exit(f"check_report.py needs build/venv (make test builds it): none in {BUILD} or above")
    check_labels(python)
    check_committed(python)
    check_committed_csvs()
    check_derived_precision()
    check_answers()


if __name__ == "__main__":
    main()
