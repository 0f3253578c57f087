"""A study merged from shares against the same study run whole: what tests/check_bench.py
(shares run one after another) and tests/check_slurm.py (a Slurm job array) both check."""
import csv
import os

TIMING_COLUMNS = {"median_ms", "min_ms", "max_ms", "ms_ci_low", "ms_ci_high", "ns_per_eval", "ns_ci_low",
                  "ns_ci_high", "rounds", "relative_cost", "relative_ci_low", "relative_ci_high",
                  "kernel_speedup", "kernel_speedup_ci_low", "kernel_speedup_ci_high"}


def table(path, drop=()):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k not in drop} for r in rows]


def files_under(folder):
    """{relative path: bytes} of every file under folder."""
    out = {}
    for root, _, names in os.walk(folder):
        for name in names:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = f.read()
    return out


def same_as_single(single, sharded, count):
    """A study merged from `count` shares (sharded) against the same study run whole (single):
    every table the same bytes (timings.csv: beyond its timing columns), every image the same,
    run.csv the whole study (the share as two numbers: a spreadsheet reads "1/1" as a date) and
    run-shares.csv each share's record."""
    for name in ("metrics.csv", "quality.csv", "table1.csv", "profiles.csv", "lattice.csv", "precision.csv"):
        if not os.path.exists(os.path.join(single, name)):
            continue
        with open(os.path.join(single, name), "rb") as a, open(os.path.join(sharded, name), "rb") as b:
            assert a.read() == b.read(), f"{name} differs between single and sharded runs"
    a = table(os.path.join(single, "timings.csv"), TIMING_COLUMNS)
    b = table(os.path.join(sharded, "timings.csv"), TIMING_COLUMNS)
    assert a == b and a, "timings.csv differs beyond its timing columns"
    images = [files_under(os.path.join(d, "images")) for d in (single, sharded)]
    assert images[0] == images[1], "the images differ: " + " ".join(
        sorted(k for k in images[0].keys() | images[1].keys() if images[0].get(k) != images[1].get(k)))
    one = {r["key"]: r["value"] for r in table(os.path.join(single, "run.csv"))}
    whole = {r["key"]: r["value"] for r in table(os.path.join(sharded, "run.csv"))}
    assert "shard" not in one and (one["shard_index"], one["shard_count"]) == ("1", "1"), one
    assert (whole["shard_index"], whole["shard_count"]) == ("all", str(count)), whole
    assert whole["jobs"] == one["jobs"], (whole, one)
    shares = table(os.path.join(sharded, "run-shares.csv"))
    per = {k: {r["key"]: r["value"] for r in shares if r["shard_index"] == str(k)}
           for k in range(1, count + 1)}
    assert sum(int(p["jobs"]) for p in per.values()) == int(one["jobs"]), per
    assert float(whole["wall_s"]) == max(float(p["wall_s"]) for p in per.values()), (whole, per)
    assert all(p["shard_index"] == str(k) for k, p in per.items()), per
    lines = [[r["line"] for r in table(os.path.join(d, "run-lines.csv"))] for d in (single, sharded)]
    assert lines[0] == lines[1] and len(lines[0]) == int(one["jobs"]), lines
    assert not os.path.exists(os.path.join(sharded, "jobs")), "merge leaves no job files"
