#!/usr/bin/env python3
"""The B-splines against an independent implementation (issue 16): scipy.ndimage.map_coordinates
of spline order 0..5, prefilter off (bspline:n=N) and on (bspline:n=N,prefilter=yes), on the ml
volume (n = 40, cell-centred, sampled here in numpy from the Marschner-Lobb formula) at random
points at least 12 samples from the lattice's edge, must equal `reconbench probe` (OpenCL, float)
within 1e-5.

Boundary conventions: reconbench reads samples outside the lattice as 0 (--edge zero) and
prefilters by the exact inverse of the sampled B-spline on that zero-padded lattice; scipy's
mode 'grid-constant' (cval 0) pads 12 zeros and prefilters with mirror symmetry beyond them. The
two coefficient sets differ by terms that fall as |z|^d with the distance d to scipy's mirror
(at least 24 samples here, |z| <= 0.43 for degree 5: below 1e-8).

usage: check_scipy.py RECONBENCH BUILD_DIR (re-runs itself under venv/bin/python of BUILD_DIR or
the nearest folder above it, build/venv, which `make test` builds from bench/requirements.txt,
when this Python has no scipy: build/sanitize finds build/venv)"""
import csv
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import scipy.ndimage as ndi
except ImportError:
    from venv_python import venv_python
    venv = venv_python(sys.argv[2])
    if venv is None or os.environ.get("CHECK_SCIPY_IN_VENV"):
        sys.exit(f"check_scipy.py needs numpy and scipy: no venv/bin/python with them in "
                 f"{sys.argv[2]} or above (make test builds build/venv)")
    os.environ["CHECK_SCIPY_IN_VENV"] = "1"
    os.execv(venv, [venv, __file__] + sys.argv[1:])

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
from baseline_scipy import ml_volume  # noqa: E402 (the ml volume of the scipy baseline)

BINARY = sys.argv[1]
N, MARGIN, COUNT, TOLERANCE = 40, 12, 2000, 1e-5


def main():
    volume, origin, spacing = ml_volume(N)
    rng = np.random.default_rng(16)
    index = rng.uniform(MARGIN, N - 1 - MARGIN, size=(COUNT, 3))  # (x, y, z) lattice units
    world = origin + spacing * index
    worst = {}
    with tempfile.TemporaryDirectory() as tmp:
        points = os.path.join(tmp, "points.csv")
        with open(points, "w") as f:
            f.write("x,y,z\n")
            for p in world:
                f.write(",".join(repr(float(v)) for v in p) + "\n")
        for order in range(6):
            for prefilter in (False, True):
                spec = f"bspline:n={order}" + (",prefilter=yes" if prefilter else "")
                out = os.path.join(tmp, "out.csv")
                subprocess.run([BINARY, "probe", "--filter", spec, "--points", points, "-o", out],
                               check=True)
                with open(out) as f:
                    mine = np.array([float(r["value"]) for r in csv.DictReader(f)])
                theirs = ndi.map_coordinates(volume.astype(np.float64), index[:, ::-1].T,
                                             order=order, prefilter=prefilter,
                                             mode="grid-constant", cval=0.0)
                error = float(np.max(np.abs(mine - theirs)))
                worst[spec] = error
                assert error <= TOLERANCE, f"{spec}: largest difference {error:.3g} from scipy"
    for spec, error in worst.items():
        print(f"{spec}: largest difference from map_coordinates {error:.2g}")


if __name__ == "__main__":
    main()
