#!/usr/bin/env python3
"""`--repeat R` of probe, render and resample: each prints one timing line on stderr in the form
docs/commands.md shows (the pattern here is made from that page's text block, so page and
program are held to each other), over exactly R runs, with min <= L <= M <= H <= max, the
interval's coverage that of the order statistics of R runs (computed here from the binomial
law), the work it names (points, rays, output samples) that of the arguments, ns a unit equal
to the median over that work, and a device that `reconbench devices` lists. The output
(CSV, PNG, NRRD) is the same bytes with and without --repeat.

usage: check_repeat.py PATH-TO-RECONBENCH
"""
import math
import os
import re
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
failures = []


def fail(message):
    failures.append(message)


def run(*args):
    return subprocess.run([BINARY] + list(args), capture_output=True, check=False)


def documented_pattern():
    """The timing line's form from docs/commands.md, as a regex with a group per placeholder."""
    text = open(os.path.join(ROOT, "docs", "commands.md"), encoding="utf-8").read()
    section = text.split("## The timing line", 1)[1].split("\n## ", 1)[0]
    form = re.search(r"^```text\n(.*?)\n```", section, re.S | re.M).group(1)
    number = r"[0-9.]+|nan|inf"
    groups = {"COMMAND": r"[a-z]+", "WHAT": r".+?", "R": r"[0-9]+", "UNIT": r"[a-z ]+?",
              "DEVICE": r".+?"}
    pattern = ""
    for piece in re.split(r"\b([A-Z]+)\b", form):
        if re.fullmatch(r"[A-Z]+", piece):
            pattern += f"(?P<{piece}>{groups.get(piece, number)})"
        else:
            pattern += re.escape(piece)
    return re.compile(pattern + r"(?P<note>;.*)?")


def coverage(runs):
    """The coverage of the median's interval from `runs` values (src/study/stats.c's rule,
    computed independently): the largest k with 1 - 2 P(B <= k - 1) >= 0.95, else k = 1."""
    def cdf(k):
        return sum(math.comb(runs, i) for i in range(k + 1)) / 2 ** runs
    best = 1 - 2 * cdf(0)
    for k in range(1, runs):
        if 2 * k >= runs or 1 - 2 * cdf(k) < 0.95:
            break
        best = 1 - 2 * cdf(k)
    return best


PATTERN = documented_pattern()
devices = run("devices").stdout.decode()


def check(command, args, output, runs, what, unit, work):
    with tempfile.TemporaryDirectory() as tmp:
        plain, timed = os.path.join(tmp, "plain" + output), os.path.join(tmp, "timed" + output)
        p = run(command, *args, "-o", plain)
        t = run(command, *args, "-o", timed, "--repeat", str(runs))
        if p.returncode or t.returncode:
            fail(f"{command}: exit {p.returncode} / {t.returncode} with --repeat: "
                 f"{t.stderr.decode()}")
            return
        if open(plain, "rb").read() != open(timed, "rb").read():
            fail(f"{command}: the output with --repeat {runs} differs from the one without")
        if any(PATTERN.fullmatch(line) for line in p.stderr.decode().splitlines()):
            fail(f"{command}: a timing line without --repeat")
        lines = [m for m in map(PATTERN.fullmatch, t.stderr.decode().splitlines()) if m]
    if len(lines) != 1:
        fail(f"{command}: {len(lines)} timing lines of the documented form, not 1: "
             f"{t.stderr.decode()!r}")
        return
    m = lines[0]
    v = {k: float(m.group(k)) for k in ("M", "L", "H", "C", "A", "B", "N")}
    where = f"{command}: '{m.group(0)}'"
    if m.group("COMMAND") != command:
        fail(f"{where}: names {m.group('COMMAND')}")
    if m.group("WHAT") != what or m.group("UNIT") != unit:
        fail(f"{where}: work '{m.group('WHAT')}', unit '{m.group('UNIT')}', not '{what}', "
             f"'{unit}'")
    if int(m.group("R")) != runs:
        fail(f"{where}: {m.group('R')} runs, not {runs}")
    if not 0 < v["A"] <= v["L"] <= v["M"] <= v["H"] <= v["B"]:
        fail(f"{where}: not 0 < min <= low <= median <= high <= max")
    if runs < 6 and (v["L"], v["H"]) != (v["A"], v["B"]):
        fail(f"{where}: below 6 runs the interval is [min, max]")
    if abs(v["C"] - 100 * coverage(runs)) > 0.051:
        fail(f"{where}: coverage {v['C']} %, not {100 * coverage(runs):.1f} % for {runs} runs")
    # M is printed to 1e-3 ms: N may differ from M / work by that much over the work
    if abs(v["N"] - v["M"] * 1e6 / work) > 0.0005e6 / work + 0.005:
        fail(f"{where}: {v['N']} ns a {unit}, not the median over {work}")
    if m.group("DEVICE") not in devices:
        fail(f"{where}: device '{m.group('DEVICE')}' is not among `reconbench devices`")
    return m


check("probe", ["--filter", "tent", "--random", "4096"], ".csv", 9, "tent, 4096 points",
      "point", 4096)
check("probe", ["--filter", "catmull-rom", "--random", "1000", "--gradient", "central"], ".csv",
      2, "catmull-rom, 1000 points", "point", 1000)
m = check("render", ["--filter", "tent", "--size", "32x24"], ".png", 3, "tent, 32x24 rays",
          "ray", 32 * 24)
note = m and re.fullmatch(r"; ([0-9.]+) reconstructions a ray", m.group("note") or "")
if m and not (note and float(note.group(1)) > 0):
    fail(f"render: no '; X reconstructions a ray' (X > 0) after '{m.group(0)}'")
check("resample", ["--filter", "tent", "--volume", "ml:n=12", "--scale", "2"], ".nrrd", 6,
      "tent, separable, 23x23x23 output samples", "sample", 23 ** 3)
check("resample", ["--filter", "bspline", "--volume", "ml:n=12", "--method", "brute-force"],
      ".nrrd", 1, "bspline, brute force, 12x12x12 output samples", "sample", 12 ** 3)

for f in failures:
    print("FAIL:", f)
if failures:
    sys.exit(1)
print("repeat: probe, render and resample print the documented timing line over R runs, "
      "their outputs unchanged")
