#!/usr/bin/env python3
"""The study runner: --shard K/N for every share then merge gives the CSVs of a single run
(timing columns aside), and every timing job runs in share 1 (so that timings of one study come
from one host); run.csv names the share as two numbers, and merged describes the whole study
(run-shares.csv keeps each share's); bad study files are refused with exit 2 and nothing
written; so is a study whose job would write outside its results folder (an absolute path, a
'..' component, or a path flag spelled so that bench cannot see it), before any job runs.
The time plan (issue 27): with --budget-s a time line is passed at most the study's budget and
its own, run.csv records the budget and the host's CPU (as /proc/cpuinfo names it),
run-lines.csv every line with its seconds, and the next run's expected total is those seconds
and the time line's budget."""
import csv
import os
import re
import subprocess
import sys
import tempfile

from study_compare import same_as_single

BINARY, STUDY = sys.argv[1], sys.argv[2]


def run(*args, expect=0):
    out = subprocess.run([BINARY, *args], capture_output=True, text=True)
    if out.returncode != expect:
        sys.exit(f"{' '.join(args)}: exit {out.returncode}, want {expect}: {out.stderr}")
    return out


def main():
    with tempfile.TemporaryDirectory() as tmp:
        single, sharded = os.path.join(tmp, "single"), os.path.join(tmp, "sharded")
        run("bench", STUDY, "-o", single)
        for k in (1, 2, 3):
            run("bench", STUDY, "-o", sharded, "--shard", f"{k}/3")
        assert not os.path.exists(os.path.join(sharded, "metrics.csv")), "shards must not merge"
        run("merge", sharded)
        same_as_single(single, sharded, 3)
        print("shards 1/3, 2/3, 3/3 + merge == single run; run.csv: shard_index and shard_count; "
              "merged, the whole study; run-shares.csv each share")
        for k in (1, 2, 3):  # the timing jobs all in share 1, the others shared out
            share = os.path.join(tmp, f"share-{k}")
            run("bench", STUDY, "-o", share, "--shard", f"{k}/3")
            names = os.listdir(os.path.join(share, "jobs"))
            timings = [n for n in names if n.endswith("-timings.csv")]
            assert bool(timings) == (k == 1), f"share {k}/3 ran timing jobs {timings}"
            assert len(names) > len(timings), f"share {k}/3 ran no other job"
        print("every timing job in share 1/3")

        bad = {"unknown job": "frobnicate --filter tent\n",
               "-o on a CSV job": "metrics --filter tent -o x.csv\n",
               "render without -o": "render --filter tent\n",
               "no jobs": "# only a comment\n",
               "bad filter": "metrics --filter nosuch\n"}
        for what, text in bad.items():
            study = os.path.join(tmp, "bad.txt")
            with open(study, "w") as f:
                f.write(text)
            out_dir = os.path.join(tmp, "bad-out")
            r = run("bench", study, "-o", out_dir, expect=2)
            assert r.stderr.count("\n") >= 1, what
            for name in ("metrics.csv", "quality.csv", "timings.csv"):
                assert not os.path.exists(os.path.join(out_dir, name)), f"{what}: wrote {name}"
        study = os.path.join(tmp, "help.txt")
        with open(study, "w") as f:
            f.write("metrics --help\n")
        r = run("bench", study, "-o", os.path.join(tmp, "help-out"))  # --help is no failure
        assert r.stdout.startswith("usage: reconbench metrics"), "a --help job prints its usage"
        with open(study, "w") as f:
            f.write("resample --filter tent -o x.nrrd\n")
        r = run("bench", study, "-o", os.path.join(tmp, "bad-out"), expect=2)
        assert "allowed: metrics, quality, time, profile, lattice, precision, render" in r.stderr, r.stderr
        escaping(tmp)
        plan(tmp)
        run("bench", STUDY, "-o", os.path.join(tmp, "x"), "--shard", "4/3", expect=2)
        run("bench", "/nonexistent/study.txt", "-o", os.path.join(tmp, "x"), expect=2)
        print(f"{len(bad) + 3} bad studies refused, a --help job run")


def escaping(tmp):
    """Line 2 of each study would write outside the results folder DIR (tmp/escape/out): the
    study is refused, exit 2, one line naming the line and the path, nothing written (no DIR)."""
    where = os.path.join(tmp, "escape")
    out_dir, outside = os.path.join(where, "out"), os.path.join(where, "outside")
    precision = "precision --filter tent --sizes 8:8:1 --storage u8 --points 64 --surface-points 16"
    render = "render --filter tent --size 8x8"
    lines = {"-o '../outside.png'": f"{render} -o ../outside.png",
             f"-o '{outside}.png'": f"{render} -o {outside}.png",
             "-o 'images/../images/x.png'": f"{render} -o images/../images/x.png",
             "--images '../outside'": f"{precision} --size 8x8 --images ../outside",
             f"'--images={outside}'": f"{precision} --size 8x8 --images={outside}",
             "'--ima'": f"{precision} --size 8x8 --ima {outside}",
             f"'-o{outside}.png'": f"{render} -o{outside}.png"}
    for named, line in lines.items():
        os.makedirs(where, exist_ok=True)
        study = os.path.join(where, "study.txt")
        with open(study, "w") as f:
            f.write(f"metrics --filter tent\n{line}\n")
        r = run("bench", study, "-o", out_dir, expect=2)
        message = r.stderr.strip().splitlines()
        assert len(message) == 1 and f"line 2: {named}" in message[0], (line, r.stderr)
        left = sorted(os.listdir(where))
        assert left == ["study.txt"], f"{line}: wrote {left}"
        os.remove(study)
    print(f"{len(lines)} studies writing outside their folder refused before any job")


def plan(tmp):
    """A study of two lines and a time line that asks for 50 s, given 6 s in all: the time line
    gets at most 6; the records; the next run expects what the records say."""
    lines = ["profile --filter tent", "metrics --filter tent",
             "time --job probe --filter tent --points 4096 --runs 2 --budget-s 50"]
    where = os.path.join(tmp, "plan")
    os.makedirs(where)
    study = os.path.join(where, "study.txt")
    with open(study, "w") as f:
        f.write("# a comment line\n" + "\n".join(lines) + "\n")
    out = os.path.join(where, "out")
    r = run("bench", study, "-o", out, "--budget-s", "6")
    given = re.search(r"bench: line 4 gets --budget-s ([0-9.]+) \(its own 50 s\)", r.stderr)
    assert given and 1 <= float(given.group(1)) <= 6, r.stderr
    with open(os.path.join(out, "run.csv"), newline="") as f:
        record = {row["key"]: row["value"] for row in csv.DictReader(f)}
    with open("/proc/cpuinfo") as f:
        names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
    assert record["budget_s"] == "6" and record["cpu"] == (names[0] if names else "unknown"), record
    with open(os.path.join(out, "run-lines.csv"), newline="") as f:
        seconds = list(csv.DictReader(f))
    assert [row["line"] for row in seconds] == lines, seconds
    assert all(float(row["wall_s"]) >= 0 for row in seconds), seconds
    r = run("bench", study, "-o", out, "--fresh")
    want = float(seconds[0]["wall_s"]) + float(seconds[1]["wall_s"]) + 50
    first = r.stderr.splitlines()[0]
    got = re.match(r"bench: 3 jobs, expected about ([0-9]+) s", first)
    assert got and abs(int(got.group(1)) - want) <= 0.5 + 1e-9, (first, want)
    assert "gets --budget-s" not in r.stderr, "without --budget-s a time line keeps its own"
    print(f"time plan: the time line given {given.group(1)} s of 6, run.csv's budget and CPU, "
          f"run-lines.csv's {len(seconds)} lines, the next run expecting {want:.1f} s")


if __name__ == "__main__":
    main()
