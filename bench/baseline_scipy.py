#!/usr/bin/env python3
"""The scipy baseline of the probe job (issue 8, issue 15, SPEC §11), timed in the rounds of
`reconbench time --baseline` (protocol: src/study/baseline.h).

usage: baseline_scipy.py RECONBENCH [--check-points M]

scipy.ndimage.map_coordinates on the same ml volume (n = 40, cell-centred, sampled here from
the Marschner-Lobb formula in numpy) at the same seeded points as `reconbench time --job
probe` (the splitmix64 stream of src/rng.h, re-implemented here): order 1 is the tent filter,
order 3 with prefilter=False the cubic B-spline, mode 'grid-constant' the zero edge; other
filters are declined. One thread, wall clock per run:
  probe-value  one map_coordinates call;
  probe        the value and a gradient the way a scipy user gets one: three more calls on
               the central-difference gradient volumes (np.gradient, computed once, not
               timed). That is not the exact gradient of the reconstruction, so only its cost
               is compared; map_coordinates has no derivative of its filters.
Cross-check when a job is prepared: at the first M points (default 65536) the values must
equal `reconbench probe` (the OpenCL kernel, float) within 1e-5, else the answer is an error.
"""
import argparse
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
ORDERS = {"tent": 1, "cubic:B=1,C=0": 3, **{f"bspline:n={n}": n for n in range(6)}}  # spec: order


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


def reconbench_values(binary, spec, count):
    """Values of `reconbench probe --random count --seed 1` (the kernel's floats) and its points."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "probe.csv")
        subprocess.run([binary, "probe", "--filter", spec, "--random", str(count), "--seed", "1",
                        "-o", path], check=True, stderr=subprocess.DEVNULL)
        data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, :3], data[:, 3]


def prepare(a, volume, gradients, origin, spacing, words):
    """`prepare NAME JOB SPEC POINTS`: (None, the job's call), or (the answer, None) where the
    baseline declines it or cannot set it up."""
    _, job, spec, points = words
    order = ORDERS.get(spec)
    if order is None:
        return f"declined map_coordinates has no {spec} (only {', '.join(ORDERS)})", None
    if job not in ("probe", "probe-value") or not points.isdigit() or int(points) < 1:
        return f"error bad request {' '.join(words)}", None
    xyz = splitmix_uniform(3 * int(points), 1).reshape(-1, 3)
    coords = lattice_coordinates(xyz, origin, spacing)

    def interpolate(v, c=coords):
        return ndi.map_coordinates(v, c, order=order, prefilter=False, mode="grid-constant",
                                   cval=0.0)

    try:
        check, expected = reconbench_values(a.reconbench, spec, a.check_points)
    except (OSError, subprocess.CalledProcessError) as e:
        return f"error cannot run {a.reconbench} probe for the cross-check: {e}", None
    if not np.array_equal(check, splitmix_uniform(3 * a.check_points, 1).reshape(-1, 3)):
        return "error the seeded points differ from reconbench's (src/rng.h)", None
    diff = float(np.max(np.abs(interpolate(volume, lattice_coordinates(check, origin, spacing))
                                - expected)))
    if not diff <= TOLERANCE:
        return (f"error {spec}: map_coordinates differs from reconbench probe by {diff:.3g} "
                f"(allowed {TOLERANCE})"), None
    print(f"baseline-scipy: {job} {spec} ready, values within {diff:.2g} of reconbench",
          file=sys.stderr)
    if job == "probe":
        return None, lambda: [interpolate(v) for v in [volume] + gradients]
    return None, lambda: interpolate(volume)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reconbench")
    parser.add_argument("--check-points", type=int, default=1 << 16)
    a = parser.parse_args()
    if a.check_points < 1:
        sys.exit(f"baseline_scipy: --check-points {a.check_points}: must be at least 1")
    volume, origin, spacing = ml_volume()
    gradients = [g.astype(np.float32) for g in np.gradient(volume, spacing)]
    jobs = []
    print(f"implementations scipy-{scipy.__version__}", flush=True)
    for line in sys.stdin:
        words = line.split()
        if len(words) == 5 and words[0] == "prepare":
            answer, call = prepare(a, volume, gradients, origin, spacing, words[1:])
            if call is not None:
                answer = f"ready {len(jobs)}"
                jobs.append(call)
        elif len(words) == 2 and words[0] == "run" and words[1].isdigit() and int(words[1]) < len(jobs):
            t0 = time.perf_counter()
            jobs[int(words[1])]()
            answer = f"ms {(time.perf_counter() - t0) * 1e3!r}"
        else:
            answer = f"error bad request {line.strip()}"
        print(answer, flush=True)


if __name__ == "__main__":
    main()
