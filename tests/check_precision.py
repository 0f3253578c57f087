#!/usr/bin/env python3
"""The precision study (reconbench precision) against bounds from the storage's own guarantee.
For the tent (a convex combination of the samples: weights >= 0 summing to 1) a sample error of
at most e moves the reconstruction by at most e everywhere, so at every point
|tent(stored) - f| <= |tent(f32) - f| + e, and by Minkowski the RMS and the maximum over the
points grow by at most e: e = half a step for u8 and u16 (the ml signal lies in [0, 1], so its
samples' range is at most 1 and the step at most 1/255 or 1/65535), e = T for zfp:accuracy=T.
Also: the columns; total_bits = bits_per_sample n^3; f32 32, u16 16, u8 8 and fixed rate R bits
a sample on lattices of whole 4^3 blocks; reversible ZFP rows equal f32's exactly; the f32 rows
equal the lattice study's at the same points (the same seeded draws); the Pareto front's images,
found independently here from the CSV; bad input refused with exit 2 and no output file."""
import csv
import io
import math
import os
import re
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
COLUMNS = ("filter,label,n,storage,bits_per_sample,total_bits,rms_error,max_error,grad_rms_error,"
           "grad_angle_mean_deg,image_rms").split(",")
STORAGES = ["f32", "u16", "u8", "zfp:rate=2", "zfp:rate=8", "zfp:accuracy=0.01",
            "zfp:accuracy=0.0001", "zfp:reversible"]
HALF_STEP = {"u8": 0.5 / 255, "u16": 0.5 / 65535}


def run(args, **kw):
    return subprocess.run([BINARY] + args, capture_output=True, text=True, **kw)


def study(tmp):
    args = ["precision", "--filter", "tent", "--filter", "catmull-rom", "--sizes", "20:28:8",
            "--points", "4096", "--surface-points", "1024", "--size", "48x48",
            "--images", os.path.join(tmp, "img"), "-o", os.path.join(tmp, "p.csv")]
    for s in STORAGES:
        args += ["--storage", s]
    r = run(args)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(tmp, "p.csv"), newline="") as fp:
        text = fp.read()
    rows = list(csv.DictReader(io.StringIO(text)))
    assert text.split("\n", 1)[0] == ",".join(COLUMNS), text[:200]
    assert len(rows) == 2 * 2 * len(STORAGES), len(rows)
    return rows


def check_bits(rows):
    for r in rows:
        n, bits = int(r["n"]), float(r["bits_per_sample"])
        assert math.isclose(float(r["total_bits"]), bits * n ** 3, rel_tol=1e-15), r
        fixed = {"f32": 32, "u16": 16, "u8": 8, "zfp:rate=2": 2, "zfp:rate=8": 8}
        if r["storage"] in fixed:
            assert bits == fixed[r["storage"]], r
        else:
            assert 0 < bits < 32, r


def check_bounds(rows):
    key = {(r["filter"], r["n"], r["storage"]): r for r in rows}
    for (f, n, s), r in key.items():
        base = key[(f, n, "f32")]
        if s == "zfp:reversible":
            for c in COLUMNS[COLUMNS.index("rms_error"):]:
                assert r[c] == base[c], (c, r, base)
        if f != "tent":
            continue
        e = HALF_STEP.get(s) or (float(s.split("=")[1]) if s.startswith("zfp:accuracy") else None)
        if e is None:
            continue
        for c in ("rms_error", "max_error"):
            # float evaluation adds rounding of about 1e-7 to both sides
            assert float(r[c]) <= float(base[c]) + e + 1e-6, (c, r, base, e)
        print(f"tent n={n} {s}: max error {float(r['max_error']):.6g} <= "
              f"{float(base['max_error']):.6g} + {e:.3g}")
    # narrower storage costs accuracy somewhere: u8 and rate 2 differ from f32
    for s in ("u8", "zfp:rate=2"):
        assert any(key[(f, n, s)]["rms_error"] != key[(f, n, "f32")]["rms_error"]
                   for f, n, _ in key), s


def check_lattice_agrees(rows):
    r = run(["lattice", "--filter", "tent", "--filter", "catmull-rom", "--sizes", "20:28:8",
             "--points", "4096"], check=True)
    for lat in csv.DictReader(io.StringIO(r.stdout)):
        mine = next(p for p in rows if p["filter"] == lat["filter"] and p["n"] == lat["n"]
                    and p["storage"] == "f32")
        for c in ("rms_error", "max_error", "grad_rms_error"):  # sums in another order
            assert math.isclose(float(mine[c]), float(lat[c]), rel_tol=1e-12), (c, mine, lat)


def file_word(text):
    return re.sub(r"[^A-Za-z0-9._]", "-", text)


def check_front(rows, tmp):
    ordered = sorted(rows, key=lambda r: (float(r["total_bits"]), float(r["rms_error"])))
    front, best = {}, math.inf
    for r in ordered:
        if float(r["rms_error"]) < best:
            best = float(r["rms_error"])
            front[f"precision-{file_word(r['filter'])}-n{r['n']}-{file_word(r['storage'])}.png"] = r
    found = sorted(os.listdir(os.path.join(tmp, "img")))
    assert found == sorted(front), (found, front)
    for name in found:
        with open(os.path.join(tmp, "img", name), "rb") as fp:
            data = fp.read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name
        assert b"storage\0" + front[name]["storage"].encode() in data, name  # its tEXt chunk
    print(f"front: {len(front)} images, as found from the CSV")


def check_bad_input(tmp):
    out = os.path.join(tmp, "bad.csv")
    for args, word in ((["--storage", "zfp:rate=0"], "zfp:rate=0"), (["--sizes", "20:10:4"], "10"),
                       (["--storage", "u12"], "u12"), (["--points", "0"], "0")):
        r = run(["precision", "--filter", "tent", "-o", out] + args)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1 and word in r.stderr, (args, r.stderr)
        assert not os.path.exists(out), args
    r = run(["precision", "-o", out])
    assert r.returncode == 2 and "--filter" in r.stderr, r.stderr


def main():
    with tempfile.TemporaryDirectory() as tmp:
        rows = study(tmp)
        check_bits(rows)
        check_bounds(rows)
        check_lattice_agrees(rows)
        check_front(rows, tmp)
        check_bad_input(tmp)
    print("precision: ok")


main()
