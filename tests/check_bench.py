#!/usr/bin/env python3
"""The study runner: --shard K/N for every share then merge gives the CSVs of a single run
(timing columns aside), and every timing job runs in share 1 (so that timings of one study come
from one host); run.csv names the share as two numbers, and merged describes the whole study
(run-shares.csv keeps each share's); bad study files are refused with exit 2 and nothing
written."""
import csv
import os
import subprocess
import sys
import tempfile

BINARY, STUDY = sys.argv[1], sys.argv[2]
TIMING_COLUMNS = {"runs", "median_ms", "min_ms", "max_ms", "ns_per_eval", "ci_low_ms", "ci_high_ms",
                  "rounds", "relative_cost", "relative_ci_low", "relative_ci_high", "versus_kernel",
                  "versus_kernel_ci_low", "versus_kernel_ci_high"}


def run(*args, expect=0):
    out = subprocess.run([BINARY, *args], capture_output=True, text=True)
    if out.returncode != expect:
        sys.exit(f"{' '.join(args)}: exit {out.returncode}, want {expect}: {out.stderr}")
    return out


def table(path, drop=()):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k not in drop} for r in rows]


def main():
    with tempfile.TemporaryDirectory() as tmp:
        single, sharded = os.path.join(tmp, "single"), os.path.join(tmp, "sharded")
        run("bench", STUDY, "-o", single)
        for k in (1, 2, 3):
            run("bench", STUDY, "-o", sharded, "--shard", f"{k}/3")
        assert not os.path.exists(os.path.join(sharded, "metrics.csv")), "shards must not merge"
        run("merge", sharded)
        for name in ("metrics.csv", "quality.csv", "table1.csv"):
            with open(os.path.join(single, name), "rb") as a, open(os.path.join(sharded, name), "rb") as b:
                assert a.read() == b.read(), f"{name} differs between single and sharded runs"
        a = table(os.path.join(single, "timings.csv"), TIMING_COLUMNS)
        b = table(os.path.join(sharded, "timings.csv"), TIMING_COLUMNS)
        assert a == b and a, "timings.csv differs beyond its timing columns"
        assert sorted(os.listdir(os.path.join(single, "images"))) == sorted(os.listdir(os.path.join(sharded, "images")))
        print("shards 1/3, 2/3, 3/3 + merge == single run")
        # run.csv: the share as two numbers (a spreadsheet reads "1/1" as a date); the merged one
        # describes the whole study, run-shares.csv keeps each share's record
        one = {r["key"]: r["value"] for r in table(os.path.join(single, "run.csv"))}
        whole = {r["key"]: r["value"] for r in table(os.path.join(sharded, "run.csv"))}
        assert "shard" not in one and (one["shard_index"], one["shard_count"]) == ("1", "1"), one
        assert (whole["shard_index"], whole["shard_count"]) == ("all", "3"), whole
        assert whole["jobs"] == one["jobs"], (whole, one)
        shares = table(os.path.join(sharded, "run-shares.csv"))
        per = {k: {r["key"]: r["value"] for r in shares if r["shard_index"] == str(k)} for k in (1, 2, 3)}
        assert sum(int(p["jobs"]) for p in per.values()) == int(one["jobs"]), per
        assert float(whole["wall_s"]) == max(float(p["wall_s"]) for p in per.values()), (whole, per)
        assert all(p["shard_index"] == str(k) for k, p in per.items()), per
        assert not os.path.exists(os.path.join(sharded, "jobs")), "merge leaves no job files"
        print("run.csv: shard_index and shard_count; merged, the whole study; run-shares.csv each share")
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
        run("bench", STUDY, "-o", os.path.join(tmp, "x"), "--shard", "4/3", expect=2)
        run("bench", "/nonexistent/study.txt", "-o", os.path.join(tmp, "x"), expect=2)
        print(f"{len(bad) + 3} bad studies refused, a --help job run")


if __name__ == "__main__":
    main()
