#!/usr/bin/env python3
"""NRRD through the command line: `resample` writes a lattice (spacings, axis mins) and
`probe --volume nrrd:path=...` reads it where the header puts it. The tent reproduces a
lattice's samples at the samples' own world positions (computed here from the header), so the
probe there must return the file's floats (within float rounding of the positions); a point
half a spacing off must be the mean of its two neighbours. `render` frames it (with --iso),
gzip and ascii read as raw does, and a bad header exits 2 with no output; so does a volume
(NRRD or raw) with a sample that is not finite, the message naming the first one's (x, y, z)
and the count.

usage: check_nrrd.py PATH-TO-RECONBENCH
"""
import csv
import gzip
import os
import struct
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
failures = []


def run(*args):
    return subprocess.run([BINARY] + list(args), capture_output=True, text=True, check=False)


def header(path):
    raw = open(path, "rb").read()
    end = raw.index(b"\n\n") + 2
    fields = {}
    for line in raw[:end].decode().splitlines()[1:]:
        if ": " in line and not line.startswith("#"):
            key, value = line.split(": ", 1)
            fields[key] = value
    return fields, raw[end:]


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "v.nrrd")
    p = run("resample", "--filter", "catmull-rom", "--volume", "ml:n=12", "--scale", "1.5",
            "--offset", "0.5", "-o", out)
    if p.returncode != 0:
        sys.exit(f"resample: exit {p.returncode}: {p.stderr}")
    fields, data = header(out)
    n = [int(x) for x in fields["sizes"].split()]
    spacing = [float(x) for x in fields["spacings"].split()]
    mins = [float(x) for x in fields["axis mins"].split()]
    values = struct.unpack(f"<{n[0] * n[1] * n[2]}f", data)
    picks = [(i, j, k) for i in (0, 3, n[0] - 1) for j in (0, 5) for k in (1, n[2] - 1)]
    points = os.path.join(tmp, "points.csv")
    with open(points, "w") as f:
        f.write("x,y,z\n")
        for i, j, k in picks:
            f.write(f"{mins[0] + i * spacing[0]!r},{mins[1] + j * spacing[1]!r},"
                    f"{mins[2] + k * spacing[2]!r}\n")
        i, j, k = 3, 5, 1  # half a spacing along x from sample (3, 5, 1)
        f.write(f"{mins[0] + 3.5 * spacing[0]!r},{mins[1] + j * spacing[1]!r},"
                f"{mins[2] + k * spacing[2]!r}\n")
    text = open(out, "rb").read()
    end = text.index(b"\n\n") + 2
    # the same samples as ascii: Python's repr of each float (as a double) reads back exactly
    numbers = "\n".join(" ".join(repr(v) for v in values[r:r + n[0]])
                        for r in range(0, len(values), n[0]))
    encoded = {"gzip": gzip.compress(text[end:]), "ascii": numbers.encode() + b"\n"}
    for name in ("raw", "gzip", "ascii"):
        path = out if name == "raw" else os.path.join(tmp, f"v-{name}.nrrd")
        if name != "raw":
            head = text[:end].replace(b"encoding: raw", f"encoding: {name}".encode())
            open(path, "wb").write(head + encoded[name])
        probed = os.path.join(tmp, f"probe-{name}.csv")
        p = run("probe", "--filter", "tent", "--volume", f"nrrd:path={path}", "--points", points,
                "-o", probed)
        if p.returncode != 0:
            failures.append(f"probe ({name}): exit {p.returncode}: {p.stderr.strip()}")
            continue
        rows = list(csv.DictReader(open(probed)))
        at = lambda i, j, k: values[i + n[0] * (j + n[1] * k)]
        for (i, j, k), row in zip(picks, rows):
            if abs(float(row["value"]) - at(i, j, k)) > 1e-5:
                failures.append(f"{name}: sample ({i},{j},{k}) probed {row['value']}, "
                                f"file {at(i, j, k)}")
        mid = (at(3, 5, 1) + at(4, 5, 1)) / 2
        if abs(float(rows[-1]["value"]) - mid) > 1e-5:
            failures.append(f"{name}: half-way point {rows[-1]['value']}, want {mid}")
    png = os.path.join(tmp, "r.png")
    p = run("render", "--filter", "catmull-rom", "--volume", f"nrrd:path={out}", "--iso", "0.5",
            "--size", "32x32", "-o", png)
    if p.returncode != 0 or not os.path.exists(png):
        failures.append(f"render of the NRRD: exit {p.returncode}: {p.stderr.strip()}")
    bad = os.path.join(tmp, "bad.nrrd")
    open(bad, "wb").write(b"NRRD0004\ntype: block\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                          b"endian: little\n\n" + bytes(32))
    target = os.path.join(tmp, "never.csv")
    p = run("probe", "--filter", "tent", "--volume", f"nrrd:path={bad}", "--random", "3",
            "-o", target)
    lines = p.stderr.strip().splitlines()
    if (p.returncode != 2 or len(lines) != 1 or "type 'block'" not in lines[0]
            or os.path.exists(target)):
        failures.append(f"bad type: exit {p.returncode}, stderr {p.stderr.strip()!r}")


def refused_non_finite(volume, named, tmp):
    """probe and render of the volume exit 2, one line naming `named`, no output written."""
    for command, extra, target in (("probe", ["--random", "3"], "never.csv"),
                                   ("render", ["--iso", "0.5", "--size", "8x8"], "never.png")):
        target = os.path.join(tmp, target)
        p = run(command, "--filter", "tent", "--volume", volume, *extra, "-o", target)
        lines = p.stderr.strip().splitlines()
        if p.returncode != 2 or len(lines) != 1 or named not in lines[0] or os.path.exists(target):
            failures.append(f"{command} {volume}: exit {p.returncode}, stderr "
                            f"{p.stderr.strip()!r}, want one line naming {named!r}")


with tempfile.TemporaryDirectory() as tmp:
    # sizes 4 3 5 (x fastest): (3, 0, 2) is sample 3 + 4 (0 + 3 * 2) = 27, (1, 2, 4) is 57
    values = [0.25 * i for i in range(60)]
    values[27] = values[57] = float("nan")
    bad = os.path.join(tmp, "nan.nrrd")
    open(bad, "wb").write(b"NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 5\n"
                          b"endian: big\nencoding: raw\n\n" + struct.pack(">60f", *values))
    refused_non_finite(f"nrrd:path={bad}", "sample (3, 0, 2) is nan (2 of 60 samples", tmp)
    raw = os.path.join(tmp, "inf.raw")
    open(raw, "wb").write(struct.pack("<60f", *[float("inf")] * 60))
    refused_non_finite(f"raw:path={raw},n=4,3,5,type=f32", "sample (0, 0, 0) is inf (60 of 60",
                       tmp)

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"NRRD: {len(picks)} samples and a half-way point probed from resample's file, raw, gzip "
      "and ascii; render framed it; a bad type and non-finite samples (NRRD, raw) refused")
