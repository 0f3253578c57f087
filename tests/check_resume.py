#!/usr/bin/env python3
"""An interrupted study loses nothing, a failed job stops nothing (issue 18).

Interrupted by SIGINT and by SIGTERM once two jobs are done, the same command again skips
every job whose output and record (the line, version, commit, device) are there, says so, runs
the rest, and joins tables equal byte for byte to an uninterrupted run's (the timings: the same
rows); --fresh runs everything again; a job whose line changed runs again. A job that fails (a
volume over the device's allocation limit) is recorded with its message, the study goes on,
the tables join every other job, the exit is non-zero naming the line; run again once the line
is fixed, only that job runs.

usage: check_resume.py PATH-TO-RECONBENCH
"""
import csv
import io
import os
import signal
import subprocess
import sys
import tempfile
import time

BINARY = sys.argv[1]
LINES = [
    "metrics --filter tent --filter catmull-rom",
    "metrics --table1",
    "quality --filter tent --points 20000 --surface-points 2000 --size 32x32",
    "render --filter bspline --size 48x48 -o images/bspline.png",
    "lattice --filter tent --filter catmull-rom --sizes 20:80:20 --points 20000",
    "quality --filter cubic-prefiltered --points 20000 --surface-points 2000 --size 32x32",
    "time --job probe --filter tent --filter catmull-rom --points 65536 --runs 3 --target-ms 50",
    "profile --filter tent",
]
TABLES = ["metrics.csv", "table1.csv", "quality.csv", "lattice.csv", "profiles.csv"]


def write_study(folder, lines, name="study.txt"):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def bench(study, out, *extra, env=None):
    return subprocess.run([BINARY, "bench", study, "-o", out, *extra], capture_output=True,
                          text=True, env=env)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def timing_keys(out):
    rows = csv.DictReader(io.StringIO(read(os.path.join(out, "timings.csv")).decode()))
    return sorted((r["filter"], r["job"]) for r in rows)


def interrupted(study, out, sig):
    """Runs the study until two jobs are done, then sends sig; the records left."""
    p = subprocess.Popen([BINARY, "bench", study, "-o", out], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    jobs = os.path.join(out, "jobs")
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None:
        if os.path.isdir(jobs) and sum(n.endswith(".done") for n in os.listdir(jobs)) >= 2:
            break
        time.sleep(0.02)
    p.send_signal(sig)
    rc = p.wait()
    assert rc != 0, f"{sig}: the study ended before it was interrupted"
    done = sorted(n for n in os.listdir(jobs) if n.endswith(".done"))
    assert 2 <= len(done) < len(LINES), done
    for table in TABLES:
        assert not os.path.exists(os.path.join(out, table)), f"{table} joined by an interrupted run"
    return done


def check_resume(folder, plain, sig):
    study = os.path.join(folder, "study.txt")
    out = os.path.join(folder, f"resumed-{int(sig)}")
    done = interrupted(study, out, sig)
    r = bench(study, out)
    assert r.returncode == 0, r.stderr
    skipped = [ln for ln in r.stderr.splitlines() if ln.endswith("skipped")]
    assert len(skipped) == len(done), (done, skipped)
    for table in TABLES:
        assert read(os.path.join(out, table)) == read(os.path.join(plain, table)), table
    assert timing_keys(out) == timing_keys(plain)
    assert os.path.exists(os.path.join(out, "images", "bspline.png"))
    assert not os.path.exists(os.path.join(out, "jobs")), os.listdir(os.path.join(out, "jobs"))
    print(f"signal {int(sig)}: {len(done)} jobs done before it, skipped on the rerun; tables as a "
          "plain run's")
    return out


def check_fresh_and_changed(folder):
    study = os.path.join(folder, "study.txt")
    out = os.path.join(folder, "fresh")
    interrupted(study, out, signal.SIGTERM)
    r = bench(study, out, "--fresh")
    assert r.returncode == 0 and "skipped" not in r.stderr, r.stderr
    out = os.path.join(folder, "changed")
    done = interrupted(study, out, signal.SIGTERM)
    changed = write_study(folder, ["metrics --filter tent --filter mitchell"] + LINES[1:],
                          "changed.txt")
    r = bench(changed, out)
    skipped = [ln for ln in r.stderr.splitlines() if ln.endswith("skipped")]
    assert r.returncode == 0 and len(skipped) == len(done) - 1, (done, skipped)
    assert not any("line 1 " in ln for ln in skipped), skipped
    print("--fresh runs every job; a changed line runs again")


def check_failure(folder, plain):
    bad = "quality --filter tent --volume ml:n=300 --points 1000 --surface-points 100 --size 16x16"
    lines = LINES[:3] + [bad] + LINES[3:]
    study = write_study(folder, lines, "failing.txt")
    out = os.path.join(folder, "failing")
    env = dict(os.environ, RECONBENCH_MAX_ALLOC="50000000")  # 300^3 floats: 108 MB
    r = bench(study, out, env=env)
    assert r.returncode != 0, r.stderr
    last = r.stderr.strip().splitlines()[-1]
    assert "1 job of study" in last and "line 4 " in last, last
    record = read(os.path.join(out, "jobs", "0004.failed")).decode()
    assert bad in record and "error: " in record and "CL_DEVICE_MAX_MEM_ALLOC_SIZE" in record, record
    for table in ("metrics.csv", "table1.csv", "lattice.csv", "profiles.csv"):
        assert read(os.path.join(out, table)) == read(os.path.join(plain, table)), table
    assert read(os.path.join(out, "quality.csv")) == read(os.path.join(plain, "quality.csv"))
    fixed = write_study(folder, lines[:3] + [bad.replace("n=300", "n=30")] + lines[4:], "failing.txt")
    r = bench(fixed, out, env=env)
    skipped = [ln for ln in r.stderr.splitlines() if ln.endswith("skipped")]
    assert r.returncode == 0 and len(skipped) == len(LINES), (r.returncode, r.stderr[-2000:])
    assert not os.path.exists(os.path.join(out, "jobs"))
    print("a failed job is recorded, the rest joined; fixed, it alone runs")


def main():
    with tempfile.TemporaryDirectory() as folder:
        study = write_study(folder, LINES)
        plain = os.path.join(folder, "plain")
        r = bench(study, plain)
        assert r.returncode == 0, r.stderr
        check_resume(folder, plain, signal.SIGINT)
        check_resume(folder, plain, signal.SIGTERM)
        check_fresh_and_changed(folder)
        check_failure(folder, plain)
    print("resume: ok")


main()
