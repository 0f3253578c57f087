#!/usr/bin/env python3
"""bench/report.py on a small study that names its filters by alias (issue 18): summary.csv keeps
each filter's canonical spec and adds the label the study line gave it; the README's tables and
the job CSVs print the label. Runs report.py under build/venv's Python (matplotlib).

usage: check_report.py RECONBENCH BUILD_DIR"""
import csv
import os
import subprocess
import sys
import tempfile

from venv_python import venv_python

BINARY, BUILD = sys.argv[1], sys.argv[2]
REPORT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", "report.py")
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


def main():
    python = venv_python(BUILD)
    if python is None:
        sys.exit(f"check_report.py needs build/venv (make test builds it): none in {BUILD} or above")
    with tempfile.TemporaryDirectory() as tmp:
        study, out = os.path.join(tmp, "study.txt"), os.path.join(tmp, "results")
        with open(study, "w") as f:
            f.write(STUDY)
        subprocess.run([BINARY, "bench", study, "-o", out], check=True, capture_output=True)
        for table in ("metrics.csv", "quality.csv", "timings.csv"):
            labels = {r["filter"]: r["label"] for r in rows(os.path.join(out, table))}
            assert labels == NAMES, f"{table}: labels {labels}"
        subprocess.run([python, REPORT, out], check=True, capture_output=True)
        summary = rows(os.path.join(out, "summary.csv"))
        assert list(summary[0])[:2] == ["filter", "label"], list(summary[0])
        assert {r["filter"]: r["label"] for r in summary} == NAMES, summary
        with open(os.path.join(out, "README.md"), encoding="utf-8") as f:
            readme = f.read()
        for name in NAMES.values():
            assert f"| `{name}` |" in readme, f"README.md: no table row for {name}"
        assert MITCHELL not in readme, "README.md prints the canonical spec, not the label"
        print(f"{len(NAMES)} filters: labels in metrics, quality, timings, summary.csv and README.md")


if __name__ == "__main__":
    main()
