#!/usr/bin/env python3
"""Determinism: render, metrics, quality, profile, lattice and resample run twice give
byte-identical files (none of them holds a timing column).

usage: check_determinism.py PATH-TO-RECONBENCH
"""
import filecmp
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
JOBS = {
    "image.png": ["render", "--filter", "catmull-rom", "--size", "96x96"],
    "exact.png": ["render", "--filter", "exact", "--size", "64x64"],
    "metrics.csv": ["metrics", "--sweep", "table1", "--filter", "w3sinc:r=3",
                    "--filter", "passband:n=5,fm=0.3"],
    "quality.csv": ["quality", "--filter", "bspline", "--filter", "rcosbell", "--points", "5000",
                    "--surface-points", "500", "--size", "48x48"],
    "profiles.csv": ["profile", "--filter", "passband:n=9,fm=0.4", "--filter", "mitchell"],
    "lattice.csv": ["lattice", "--filter", "cubic-prefiltered", "--filter", "wsinc:r=3",
                    "--sizes", "20:40:10", "--points", "4000"],
    "volume.nrrd": ["resample", "--filter", "catmull-rom", "--scale", "1.5", "--offset", "0.25"],
}


def run_all(folder):
    for name, args in JOBS.items():
        out = subprocess.run([BINARY] + args + ["-o", f"{folder}/{name}"], capture_output=True,
                             check=False)
        if out.returncode != 0:
            sys.exit(f"{' '.join(args)}: exit {out.returncode}: {out.stderr.decode()}")


with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
    run_all(a)
    run_all(b)
    for name in JOBS:
        if not filecmp.cmp(f"{a}/{name}", f"{b}/{name}", shallow=False):
            sys.exit(f"{name}: two runs differ")
    print(f"{len(JOBS)} outputs identical over two runs")
