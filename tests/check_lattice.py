#!/usr/bin/env python3
"""The sparse-lattice study (reconbench lattice) against approximation theory: as the spacing h
goes to 0 the value error falls as h^L, L the filter's approximation order (Strang-Fix: the
degree of the polynomials it reproduces, plus one): 2 for the tent and the B-spline, 3 for
Catmull-Rom, 3 for the cardinal quadratic spline, 4 for the cardinal cubic spline
(cubic-prefiltered) and o-MOMS 3 (SPEC §15; the degree-5 families' order 6 puts their errors at
float rounding, 1e-7, already at n = 128, so they are not fitted here). Between n = 128 and 192
(spacings 1/64, 1/96: far past the signal's band limit, errors still well above float
rounding) the slope must be within 0.3 of L; on coarser lattices higher-order terms still
count (Catmull-Rom shows 3.4 between 64 and 128). The lattice families on BCC and FCC: 2 sampled
plainly, 4 and 3 prefiltered (the quintic BCC and six-direction FCC box splines), 4 for the
quasi-interpolating tricubic B-spline on BCC (bcc-cubic). Also: the rows
come as lattice.csv says, and a bad --sizes is refused with one line and exit 2."""
import csv
import io
import math
import subprocess
import sys

BINARY = sys.argv[1]
ORDERS = {"tent": 2, "bspline:n=3": 2, "bspline:n=5": 2, "cubic:B=0,C=0.5": 3, "bspline:n=2,prefilter=yes": 3,
          "bspline:n=3,prefilter=yes": 4, "omoms:n=3": 4}
LATTICE_ORDERS = {"bcc-linear": ("bcc", 2), "bcc-trilinear": ("bcc", 2), "bcc-quintic": ("bcc", 2),
                  "bcc-quintic:prefilter=yes": ("bcc", 4), "bcc-cubic": ("bcc", 4), "fcc-trilinear": ("fcc", 2), "fcc-six": ("fcc", 2),
                  "fcc-six:prefilter=yes": ("fcc", 3)}
SPECS = ["tent", "bspline", "bspline:n=5", "catmull-rom", "bspline:n=2,prefilter=yes", "cubic-prefiltered",
         "omoms"]


def slope(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    args = [BINARY, "lattice", "--sizes", "128:192:64", "--points", "65536"]
    for s in SPECS:
        args += ["--filter", s]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == ("filter,label,n,spacing,storage,bits_per_sample,rms_error,max_error,"
                             "grad_rms_error,grad_max_error,grad_angle_mean_deg,grad_angle_p95_deg,lattice,samples").split(",")
    assert all(r["lattice"] == "cc" and int(r["samples"]) == int(r["n"]) ** 3 for r in rows)
    assert len(rows) == 2 * len(SPECS), len(rows)
    for name, order in ORDERS.items():
        mine = [r for r in rows if r["filter"] == name]
        assert [int(r["n"]) for r in mine] == [128, 192], mine
        for r in mine:
            assert math.isclose(float(r["spacing"]), 2 / int(r["n"])), r
        k = slope([math.log(float(r["spacing"])) for r in mine],
                  [math.log(float(r["rms_error"])) for r in mine])
        assert abs(k - order) <= 0.3, f"{name}: error order {k:.2f}, approximation order {order}"
        print(f"{name}: value error order {k:.2f} (theory {order})")
    # the lattice families on their own lattices at about n^3 samples (n per coset the nearest
    # whole (n^3 / cosets)^(1/3)): the box splines sampled plainly approximate to order 2 (they
    # reproduce linear functions only); prefiltered, the quintic BCC spline reaches its order 4
    # and the six-direction FCC spline its order 3 (Entezari et al. 2008; Kim et al. 2008)
    args = [BINARY, "lattice", "--sizes", "96:160:64", "--points", "16384"]
    for s in LATTICE_ORDERS:
        args += ["--filter", s]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    for name, (lattice, order) in LATTICE_ORDERS.items():
        mine = [r for r in rows if r["filter"] == name]
        cosets = {"bcc": 2, "fcc": 4}[lattice]
        assert [r["lattice"] for r in mine] == [lattice] * 2, mine
        for r, nominal in zip(mine, (96, 160)):
            n = int(r["n"])
            assert n == round((nominal ** 3 / cosets) ** (1 / 3)) and int(r["samples"]) == cosets * n ** 3, r
        k = slope([math.log(float(r["spacing"])) for r in mine],
                  [math.log(float(r["rms_error"])) for r in mine])
        assert abs(k - order) <= 0.3, f"{name}: error order {k:.2f}, approximation order {order}"
        print(f"{name}: value error order {k:.2f} (theory {order})")
    # time: each filter on its own lattice, the ml signal at about the volume's sample count
    out = subprocess.run([BINARY, "time", "--job", "probe", "--points", "256", "--runs", "1",
                          "--budget-s", "0", "--volume", "ml:n=16", "--reference", "tent",
                          "--filter", "tent", "--filter", "bcc-linear", "--filter", "fcc-six"],
                         capture_output=True, text=True, check=True).stdout
    volumes = {r["filter"]: r["volume"] for r in csv.DictReader(io.StringIO(out))}
    assert volumes == {"tent": "ml:n=16,fm=6,alpha=0.25",
                       "bcc-linear": "ml:n=13,fm=6,alpha=0.25,lattice=bcc",  # 2 13^3 = 4394 ~ 16^3
                       "fcc-six": "ml:n=10,fm=6,alpha=0.25,lattice=fcc"}, volumes  # 4 10^3 = 4000
    print("time: the bcc and fcc filters on their own lattices at about 16^3 samples")
    # --storage: ZFP's reversible mode changes nothing, u8 costs 8 bits and some error
    runs = {}
    for storage in ("f32", "zfp:reversible", "u8"):
        out = subprocess.run([BINARY, "lattice", "--filter", "catmull-rom", "--sizes", "20:24:4",
                              "--points", "4096", "--storage", storage],
                             capture_output=True, text=True, check=True).stdout
        runs[storage] = list(csv.DictReader(io.StringIO(out)))
        assert all(r["storage"] == storage for r in runs[storage]), runs[storage]
    for f32, lossless, u8 in zip(runs["f32"], runs["zfp:reversible"], runs["u8"]):
        assert lossless["rms_error"] == f32["rms_error"], (lossless, f32)
        assert float(f32["bits_per_sample"]) == 32 and float(u8["bits_per_sample"]) == 8
        assert 0 < float(lossless["bits_per_sample"]) < 32
        assert u8["rms_error"] != f32["rms_error"]
    print("storage: zfp:reversible equals f32, u8 costs 8 bits")
    for bad in ("80:20:4", "20:80", "20:80:0", "2:80:4", "x:80:4"):
        r = subprocess.run([BINARY, "lattice", "--filter", "tent", "--sizes", bad],
                           capture_output=True, text=True)
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and not r.stdout, (bad, r)
    print("5 bad --sizes refused")


if __name__ == "__main__":
    main()
