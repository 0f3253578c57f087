#!/usr/bin/env python3
"""Compares two results folders of `reconbench bench` (for a change that must keep every output
byte-identical): every PNG, NRRD and CSV file of one must be in the other with the same bytes,
except the columns that hold timings or the run's circumstances, which are dropped before the
comparison (timings.csv: rounds, median_ms, min_ms, max_ms, ns_per_eval, their intervals and ratios; run.csv: date,
git_commit, wall_s). Exit 0 when they agree, 1 with the differences listed.

usage: compare-results.py DIR_A DIR_B
"""
import csv
import io
import pathlib
import sys

TIMING_COLUMNS = {"median_ms", "min_ms", "max_ms", "ms_ci_low", "ms_ci_high", "ns_per_eval", "ns_ci_low",
                  "ns_ci_high", "rounds", "relative_cost", "relative_ci_low", "relative_ci_high",
                  "kernel_speedup", "kernel_speedup_ci_low", "kernel_speedup_ci_high"}
RUN_KEYS = {"date", "git_commit", "wall_s"}


def comparable(path):
    """The file's bytes, or for a CSV its text without the timing columns or run keys."""
    data = path.read_bytes()
    if path.suffix != ".csv":
        return data
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"), newline="")))
    if path.name == "run.csv":
        rows = [r for r in rows if r and r[0] not in RUN_KEYS]
    elif rows:
        keep = [i for i, name in enumerate(rows[0]) if name not in TIMING_COLUMNS]
        rows = [[r[i] for i in keep if i < len(r)] for r in rows]
    return "\n".join(",".join(r) for r in rows).encode()


def files(folder):
    return {p.relative_to(folder) for p in folder.rglob("*")
            if p.is_file() and p.suffix in (".csv", ".png", ".nrrd")}


def main():
    a, b = (pathlib.Path(d) for d in sys.argv[1:3])
    fa, fb = files(a), files(b)
    problems = [f"only in {a}: {p}" for p in sorted(fa - fb)]
    problems += [f"only in {b}: {p}" for p in sorted(fb - fa)]
    for p in sorted(fa & fb):
        if comparable(a / p) != comparable(b / p):
            problems.append(f"differs: {p}")
    for line in problems:
        print(line)
    print(f"{len(fa & fb)} files compared, {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main())
