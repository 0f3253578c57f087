#!/usr/bin/env python3
"""The scipy baseline of the probe job (issue 8, SPEC §11).

usage: baseline_scipy.py RECONBENCH [--points N] [--runs R] [--check-points M] -o FILE

scipy.ndimage.map_coordinates on the same ml volume (n = 40, cell-centred, sampled here from
the Marschner-Lobb formula in numpy) at the same seeded points as `reconbench time --job
probe` (the splitmix64 stream of src/rng.h, re-implemented here): order 1 is the tent filter,
order 3 with prefilter=False the cubic B-spline, mode 'grid-constant' the zero edge.

Timings (one thread, wall clock, a warm-up then the median of R runs):
  probe-value  one map_coordinates call;
  probe        the value and a gradient the way a scipy user gets one: three more calls on
               the central-difference gradient volumes (np.gradient, computed once, not
               timed). That is not the exact gradient of the reconstruction, so only its cost
               is compared; map_coordinates has no derivative of its filters.

Cross-check: at the first M points the values must equal `reconbench probe` (the OpenCL
kernel, float) within 1e-5; the largest difference goes into the CSV, and a larger one is an
error (exit 1).
CSV: filter,job,implementation,threads,points,runs,median_ms,ns_per_eval,check_points,
max_abs_difference
"""
import argparse
import csv
import io
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
import scipy.ndimage as ndi

TOLERANCE = 1e-5
FILTERS = [("tent", "tent", 1), ("bspline", "cubic:B=1,C=0", 3)]  # spec, canonical name, order


def splitmix_uniform(count, seed, lo=-1.0, hi=1.0):
    """The first count numbers of src/rng.h's stream (rb_rng_uniform), uniform in [lo, hi)."""
    with np.errstate(over="ignore"):
        i = np.arange(1, count + 1, dtype=np.uint64)
        z = np.uint64(seed) + i * np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return lo + (hi - lo) * (z >> np.uint64(11)).astype(np.float64) * 2.0**-53


def ml_volume(n=40, fm=6.0, alpha=0.25):
    """The ml volume's samples as float32, indexed [z, y, x], and origin, spacing of its axes."""
    spacing = 2.0 / n
    origin = -1 + spacing / 2
    c = origin + spacing * np.arange(n)
    z, y, x = np.meshgrid(c, c, c, indexing="ij")
    r = np.sqrt(x * x + y * y)
    rho_r = np.cos(2 * math.pi * fm * np.cos(math.pi * r / 2))
    rho = (1 - np.sin(math.pi * z / 2) + alpha * (1 + rho_r)) / (2 * (1 + alpha))
    return rho.astype(np.float32), origin, spacing


def lattice_coordinates(xyz, origin, spacing):
    """(3, N) coordinates in map_coordinates' axis order (z, y, x) of world points (N, 3)."""
    return ((xyz[:, ::-1] - origin) / spacing).T.copy()


def median_ms(call, runs):
    call()  # warm-up
    ms = []
    for _ in range(runs):
        t0 = time.perf_counter()
        call()
        ms.append((time.perf_counter() - t0) * 1e3)
    return float(np.median(ms))


def reconbench_values(binary, spec, count):
    """Values of `reconbench probe --random count --seed 1` (the kernel's floats) and its points."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "probe.csv")
        subprocess.run([binary, "probe", "--filter", spec, "--random", str(count), "--seed", "1",
                        "-o", path], check=True, stderr=subprocess.DEVNULL)
        data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, :3], data[:, 3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reconbench")
    parser.add_argument("--points", type=int, default=1 << 20)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--check-points", type=int, default=1 << 16)
    parser.add_argument("-o", dest="output", required=True)
    a = parser.parse_args()
    for name, value, low in (("--points", a.points, 1), ("--runs", a.runs, 1),
                             ("--check-points", a.check_points, 1)):
        if value < low:
            sys.exit(f"baseline_scipy: {name} {value}: must be at least {low}")

    volume, origin, spacing = ml_volume()
    gradients = [g.astype(np.float32) for g in np.gradient(volume, spacing)]
    xyz = splitmix_uniform(3 * a.points, 1).reshape(-1, 3)
    coords = lattice_coordinates(xyz, origin, spacing)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["filter", "job", "implementation", "threads", "points", "runs", "median_ms",
                "ns_per_eval", "check_points", "max_abs_difference"])
    for spec, name, order in FILTERS:
        def interpolate(v, c=coords):
            return ndi.map_coordinates(v, c, order=order, prefilter=False, mode="grid-constant",
                                       cval=0.0)

        points, expected = reconbench_values(a.reconbench, spec, a.check_points)
        if not np.array_equal(points, xyz[:a.check_points]):
            sys.exit("baseline_scipy: the seeded points differ from reconbench's (src/rng.h)")
        got = interpolate(volume, lattice_coordinates(points, origin, spacing))
        diff = float(np.max(np.abs(got - expected)))
        jobs = [("probe", lambda: [interpolate(v) for v in [volume] + gradients]),
                ("probe-value", lambda: interpolate(volume))]
        for job, call in jobs:
            ms = median_ms(call, a.runs)
            w.writerow([name, job, f"scipy {scipy.__version__}", 1, a.points, a.runs, repr(ms),
                        repr(ms * 1e6 / a.points), a.check_points, repr(diff)])
            print(f"baseline-scipy: {name} {job} {ms * 1e6 / a.points:.1f} ns/eval, "
                  f"values within {diff:.2g} of reconbench", file=sys.stderr)
        if not diff <= TOLERANCE:
            sys.exit(f"baseline_scipy: {name}: map_coordinates differs from reconbench probe by "
                     f"{diff:.3g} (allowed {TOLERANCE})")
    folder = os.path.dirname(a.output) or "."
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(a.output) + ".tmp.", dir=folder)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(out.getvalue())
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
