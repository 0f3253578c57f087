#!/usr/bin/env python3
"""A job that needs a device buffer larger than the device allows in one allocation is bad input:
exit 2 with the limit named, and no output file (docs/commands.md, "Behaviour common to every
command"). The limit is lowered with RECONBENCH_MAX_ALLOC so that small jobs reach it; the 40^3
ml volume alone needs 256000 bytes on the device. Through every command that uploads a
reconstruction. Likewise a texture filter (weights=texture) on a device without images
(RECONBENCH_NO_IMAGES=1 takes the device as one): exit 2, one line naming the device; its
emulation (weights=8bit) still runs.

usage: check_device_limit.py PATH-TO-RECONBENCH
"""
import os
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
JOBS = {
    "probe": ["probe", "--filter", "tent", "--random", "10"],
    "probe-prefiltered": ["probe", "--filter", "cubic-prefiltered", "--random", "10"],
    "render": ["render", "--filter", "bspline", "--size", "16x16"],
    "render-exact": ["render", "--filter", "exact", "--size", "16x16"],
    "resample": ["resample", "--filter", "catmull-rom"],
    "quality": ["quality", "--filter", "tent", "--points", "100", "--surface-points", "10",
                "--size", "16x16"],
    "time": ["time", "--job", "probe", "--filter", "tent", "--points", "100", "--runs", "1"],
}
env = dict(os.environ, RECONBENCH_MAX_ALLOC="100000")
failures = []
with tempfile.TemporaryDirectory() as folder:
    for name, args in JOBS.items():
        out = os.path.join(folder, name + ".out")
        run = subprocess.run([BINARY] + args + ["-o", out], env=env, capture_output=True,
                             text=True, check=False)
        if run.returncode != 2 or "CL_DEVICE_MAX_MEM_ALLOC_SIZE" not in run.stderr:
            failures.append(f"{name}: exit {run.returncode}, stderr {run.stderr.strip()!r}")
        elif os.path.exists(out):
            failures.append(f"{name}: left {out}")
    # the same jobs under the real limit succeed (the lowered limit is what refused them)
    run = subprocess.run([BINARY] + JOBS["probe"] + ["-o", os.path.join(folder, "ok.csv")],
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        failures.append(f"probe without the lowered limit: exit {run.returncode}")
    run = subprocess.run([BINARY, "probe", "--filter", "tent", "--random", "1"],
                         env=dict(os.environ, RECONBENCH_MAX_ALLOC="lots"), capture_output=True,
                         text=True, check=False)
    if run.returncode != 2 or "RECONBENCH_MAX_ALLOC" not in run.stderr:
        failures.append(f"bad RECONBENCH_MAX_ALLOC: exit {run.returncode}, {run.stderr.strip()!r}")
    no_images = dict(os.environ, RECONBENCH_NO_IMAGES="1")
    device = subprocess.run([BINARY, "devices"], capture_output=True, text=True,
                            check=True).stdout
    for name, args in JOBS.items():
        if name in ("render-exact", "resample"):
            continue
        args = [a + "-texture" if a in ("tent", "bspline", "cubic-prefiltered") else a for a in args]
        out = os.path.join(folder, name + "-texture.out")
        run = subprocess.run([BINARY] + args + ["-o", out], env=no_images, capture_output=True,
                             text=True, check=False)
        lines = run.stderr.strip().splitlines()
        named = [ln for ln in lines if "image support" in ln]
        if (run.returncode != 2 or len(named) != 1 or named[0].split("'")[3] not in device
                or os.path.exists(out)):
            failures.append(f"{name} with a texture filter and no images: exit {run.returncode}, "
                            f"{run.stderr.strip()!r}")
    run = subprocess.run([BINARY, "probe", "--filter", "tent:weights=8bit", "--random", "5"],
                         env=no_images, capture_output=True, text=True, check=False)
    if run.returncode != 0:
        failures.append(f"the emulation without images: exit {run.returncode}, {run.stderr!r}")
for line in failures:
    print(line)
if failures:
    sys.exit(1)
print(f"{len(JOBS)} jobs over the device's allocation limit exit 2; texture filters without "
      "images too")
