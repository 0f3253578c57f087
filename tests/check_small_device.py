#!/usr/bin/env python3
"""The paths a device other than PoCL's CPU takes, faked through reconbench's OpenCL layer.

- A small constant buffer (RECONBENCH_MAX_CONSTANT, bytes; GPUs have 64 KB where PoCL has
  512 KB): a filter whose words (rb_filter_words, 5 + parameters + its table, as the device's
  real) are more than it holds is built with -DRB_WORDS_GLOBAL (RECONBENCH_TRACE shows the
  options) and reads them from global memory; one that fits keeps __constant. The outputs of
  probe, render, metrics and resample are byte-identical either way.
- No cl_khr_fp64 (RECONBENCH_NO_FP64=1): the metrics programs are built without -DRB_FP64.
- A bad RECONBENCH_MAX_CONSTANT is refused with exit 2, naming it.

usage: check_small_device.py PATH-TO-RECONBENCH
"""
import os
import subprocess
import sys
import tempfile

BINARY = sys.argv[1]
# pass-band n=5, 64 offsets: a table of (64 + 1) 5 + 64 5 = 645 words, 2580 bytes as floats;
# the tent's and Catmull-Rom's words are 5 + the parameters (under 100 bytes)
LIMIT = "1024"
VOLUME = ["--volume", "ml:n=12"]
JOBS = {
    "probe": lambda f, o: ["probe", "--filter", f, "--random", "50", "-o", o] + VOLUME,
    "render": lambda f, o: ["render", "--filter", f, "--size", "24x24", "-o", o] + VOLUME,
    "metrics": lambda f, o: ["metrics", "--filter", f, "-o", o],
    "resample": lambda f, o: ["resample", "--filter", f, "--scale", "1.5", "-o", o, "--volume",
                              "ml:n=8"],
}
FILTERS = {"passband": True, "catmull-rom": False, "tent": False}  # words beyond LIMIT?
failures = []


def run(args, env, trace=None):
    env = dict(env)
    if trace:
        env["RECONBENCH_TRACE"] = trace
    return subprocess.run([BINARY] + args, env=env, capture_output=True, text=True, check=False)


with tempfile.TemporaryDirectory() as folder:
    small = dict(os.environ, RECONBENCH_MAX_CONSTANT=LIMIT)
    for job, make in JOBS.items():
        for f, beyond in FILTERS.items():
            outputs = []
            for name, env in (("device", os.environ), ("small", small)):
                out = os.path.join(folder, f"{job}-{name}.out")
                trace = os.path.join(folder, f"{job}-{f}-{name}.trace")
                p = run(make(f, out), env, trace)
                if p.returncode != 0:
                    failures.append(f"{job} {f} ({name}): exit {p.returncode}: {p.stderr.strip()}")
                    continue
                builds = [ln for ln in open(trace) if ln.startswith("build ")]
                global_words = ["-DRB_WORDS_GLOBAL" in b for b in builds]
                want = beyond and name == "small"
                if not builds or any(g != want for g in global_words):
                    failures.append(f"{job} {f} ({name}): builds {builds}, expected words "
                                    f"{'global' if want else 'constant'}")
                outputs.append(open(out, "rb").read())
            if len(outputs) == 2 and outputs[0] != outputs[1]:
                failures.append(f"{job} {f}: output differs with a {LIMIT}-byte constant buffer")
    p = run(["metrics", "--filter", "tent", "-o", os.path.join(folder, "m.csv")],
            dict(os.environ, RECONBENCH_NO_FP64="1"), os.path.join(folder, "fp32.trace"))
    builds = [ln for ln in open(os.path.join(folder, "fp32.trace")) if ln.startswith("build ")]
    if p.returncode != 0 or not builds or any("-DRB_FP64" in b for b in builds):
        failures.append(f"metrics with RECONBENCH_NO_FP64=1: exit {p.returncode}, builds {builds}")
    # the device as it is (make test-fp32 sets RECONBENCH_NO_FP64 for the whole suite)
    as_is = {k: v for k, v in os.environ.items() if k != "RECONBENCH_NO_FP64"}
    device = int(os.environ.get("RECONBENCH_DEVICE") or 0)
    listed = run(["devices"], as_is).stdout.splitlines()[1 + device].split()
    p = run(["metrics", "--filter", "tent", "-o", os.path.join(folder, "m.csv")], as_is,
            os.path.join(folder, "fp64.trace"))
    builds = [ln for ln in open(os.path.join(folder, "fp64.trace")) if ln.startswith("build ")]
    if p.returncode != 0 or any("-DRB_FP64" in b for b in builds) != (listed[-1] == "yes"):
        failures.append(f"metrics on the fp64 device: exit {p.returncode}, builds {builds}")
    out = os.path.join(folder, "bad.csv")
    p = run(["probe", "--filter", "tent", "--random", "1", "-o", out],
            dict(os.environ, RECONBENCH_MAX_CONSTANT="64k"))
    if p.returncode != 2 or "RECONBENCH_MAX_CONSTANT '64k'" not in p.stderr or os.path.exists(out):
        failures.append(f"bad RECONBENCH_MAX_CONSTANT: exit {p.returncode}, {p.stderr.strip()!r}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"small device: {len(JOBS) * len(FILTERS)} jobs byte-identical with a {LIMIT}-byte constant "
      "buffer, words global exactly where they do not fit; no-fp64 metrics built in float")
