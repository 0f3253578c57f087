#!/usr/bin/env python3
"""Every kernel through a strict OpenCL implementation (issue 18).

  check_kernels.py oclgrind RECONBENCH BUILD_DIR
      runs every kernel (probe value and value + gradient for every family and path, render,
      metrics, resample both ways, the peaks and bounds, filter_eval and args_layout through
      the unit tests) at small sizes under Oclgrind with its memory checks, data-race
      detection and API checks. Any Oclgrind report, a failed command, or launches other than
      expected fail; then every kernel of kernels/*.cl must have run.
  check_kernels.py strict RECONBENCH
      runs the same commands on the default device, collects every (file, options) the
      program built (RECONBENCH_TRACE), and compiles each offline with clang's OpenCL front
      end and -Werror: as OpenCL C 1.2, and as OpenCL C 3.0 with fp64 and images off (the
      fp64 programs as a device without cl_khr_fp64 gets them; texture programs, which such a
      device refuses, skipped).
"""
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KERNELS = os.path.join(ROOT, "kernels")

# One filter of every family, and every path a family's program can take: separable points
# as lanes, spherical rows of taps, tables (pass-band, windows), prefiltered coefficients,
# normalised by sum, the 8-bit fetch emulation and the texture unit.
FILTERS = ["tent", "catmull-rom", "gauss", "cosbell", "wsinc:r=3", "rcosbell", "w3sinc:r=2",
           "passband", "bspline:n=5", "cubic-prefiltered", "omoms", "sinc:window=kaiser",
           "sinc:norm=sum", "spline:n=16", "tent:weights=8bit", "bspline:weights=8bit",
           "tent-texture", "bspline-texture"]
VOLUME = ["--volume", "ml:n=10"]


def commands(tmp):
    """(command arguments, {kernel: launches}) for every check."""
    out = lambda name: os.path.join(tmp, name)
    probe = ["probe", "--random", "20"] + VOLUME
    for f in FILTERS:
        yield probe + ["--filter", f, "-o", out("p.csv")], {"probe": 1}
        if "texture" not in f and "weights" not in f:  # not shift-invariant: no metrics
            yield ["metrics", "--filter", f, "-o", out("m.csv")], {"transform": 1, "sum_grid": 1}
    yield probe + ["--filter", "exact", "-o", out("p.csv")], {"probe_exact": 1}
    for extra in (["--edge", "clamp"], ["--gradient", "central"], ["--gradient", "lattice"],
                  ["--storage", "u8", "--device-type", "stored"],
                  ["--storage", "u16", "--device-type", "stored", "--edge", "clamp"]):
        for f in ("catmull-rom", "w3sinc:r=2"):
            yield probe + ["--filter", f, "-o", out("p.csv")] + extra, {"probe": 1}
    yield probe + ["--filter", "tent-texture", "--edge", "clamp", "-o", out("p.csv")], {"probe": 1}
    # the lattice families (a 3D weight over the cosets: rb_reconstruct_box) on their lattices
    for f, lattice in (("bcc-linear", "bcc"), ("bcc-trilinear", "bcc"), ("bcc-quintic", "bcc"),
                       ("bcc-cubic", "bcc"), ("fcc-trilinear", "fcc"), ("fcc-six", "fcc")):
        on = ["probe", "--random", "20", "--volume", "ml:n=6,lattice=" + lattice, "--filter", f,
              "-o", out("p.csv")]
        for extra in ([], ["--edge", "clamp"], ["--gradient", "central"],
                      ["--storage", "u8", "--device-type", "stored"]):
            yield on + extra, {"probe": 1}
    # their metrics: the gain over the Nyquist region's points, with the sampled kernel's symbol
    for f in ("bcc-trilinear", "fcc-six:prefilter=yes"):
        yield ["metrics", "--filter", f, "-o", out("m.csv")], {"transform": 1, "sum_grid": 1}
    render = ["render", "--size", "12x12"] + VOLUME
    for f in ("tent", "catmull-rom", "w3sinc:r=2", "tent-texture", "exact"):
        yield render + ["--filter", f, "-o", out("r.png")], {"render": 1}
    yield ["render", "--size", "12x12", "--volume", "ml:n=6,lattice=fcc", "--filter", "fcc-six",
           "-o", out("r.png")], {"render": 1}
    yield render + ["--filter", "catmull-rom", "--gradient", "central", "--full-march",
                    "-o", out("r.png")], {"render": 1}
    resample = ["resample", "--filter", "catmull-rom", "--volume", "ml:n=8", "--scale", "1.5",
                "-o", out("v.nrrd")]
    yield resample + ["--method", "separable"], {"resample_axis": 3}
    yield resample + ["--method", "brute-force"], {"resample_brute": 1}
    # the time jobs' own kernels: bounds and peaks, one round each after the warm-up
    time = ["time", "--filter", "catmull-rom", "--points", "64", "--size", "8x8", "--runs", "1",
            "--budget-s", "0", "-o", out("t.csv")] + VOLUME
    yield time + ["--job", "probe-value", "--job", "probe-loads", "--job", "probe-value-loads",
                  "--job", "probe-arith", "--job", "peak-flops", "--job", "peak-gather",
                  "--job", "peak-load-cached", "--job", "peak-bandwidth"], None
    # the value alone row by row (rb_points_value_rows), whose loads of 8 or 16 lanes read past
    # rows of 5, 6 and 10 taps into the border; the central gradient's values too
    rows = ["time", "--points", "64", "--runs", "1", "--budget-s", "0", "-o", out("t.csv")] + VOLUME
    for f in ("passband", "spline:n=36", "sinc:r=5"):
        rows += ["--filter", f]
    yield rows + ["--job", "probe-value", "--job", "probe-central"], None


# A small device, as Oclgrind can pretend to be one: 1 KB of constant memory (the pass-band
# table's 2.6 KB of words must go to global memory, or the launch fails), work-groups of at
# most 16 (render's 8x8 tiles and the grid sum's 128 must shrink), 64 bytes of local memory.
SMALL_DEVICE = ["--constant-mem-size", "1024", "--max-wgsize", "16", "--local-mem-size", "64"]


def small_device_commands(tmp):
    out = lambda name: os.path.join(tmp, name)
    yield ["probe", "--random", "20", "--filter", "passband", "-o", out("p.csv")] + VOLUME, {"probe": 1}
    yield ["probe", "--random", "20", "--filter", "w3sinc:r=2", "-o", out("p.csv")] + VOLUME, {"probe": 1}
    yield ["render", "--size", "12x12", "--filter", "passband", "-o", out("r.png")] + VOLUME, {"render": 1}
    yield ["metrics", "--filter", "passband", "-o", out("m.csv")], {"transform": 1, "sum_grid": 1}
    yield (["resample", "--filter", "passband", "--volume", "ml:n=8", "--scale", "1.5",
            "-o", out("v.nrrd")], {"resample_axis": 3})


UNIT_TESTS = {"test_filters": "filter_eval", "test_cl": "args_layout"}


def kernel_names():
    names = set()
    for f in os.listdir(KERNELS):
        if f.endswith(".cl"):
            names |= set(re.findall(r"__kernel\s+void\s+(\w+)", open(os.path.join(KERNELS, f)).read()))
    return names


def run(cmd, env, what):
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {what} exit {p.returncode}\n{p.stdout[-2000:]}{p.stderr[-4000:]}")
    return p


def traced(trace):
    """The launches by kernel and the (file, options) builds of one run's trace (then removed)."""
    counts, builds = collections.Counter(), []
    if os.path.exists(trace):
        for line in open(trace):
            if line.startswith("launch "):
                counts[line.split()[1]] += 1
            elif line.startswith("build "):
                builds.append(tuple(line.rstrip("\n").split(" ", 2)[1:]))
        os.remove(trace)
    return counts, builds


def oclgrind(reconbench, build):
    build = os.path.abspath(build)
    if not shutil.which("oclgrind"):
        sys.exit("FAIL: oclgrind not found (apt-get install -y oclgrind)")
    ran = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        trace, log = os.path.join(tmp, "trace"), os.path.join(tmp, "oclgrind.log")
        env = dict(os.environ, RECONBENCH_TRACE=trace)
        grind = ["oclgrind", "--check-api", "--data-races", "--log", log]
        checks = [(args, expect, []) for args, expect in commands(tmp)]
        checks += [(args, expect, SMALL_DEVICE) for args, expect in small_device_commands(tmp)]
        for t, kernel in UNIT_TESTS.items():
            checks.append(([os.path.join(build, "tests", t)], {kernel: None}, []))
        for n, (args, expect, device) in enumerate(checks, 1):
            what = " ".join(args) + (" (on a small device)" if device else "")
            cmd = grind + device + (args if args[0].startswith("/") else [reconbench] + args)
            run(cmd, env, what)
            report = open(log).read() if os.path.exists(log) else ""
            if report.strip():
                sys.exit(f"FAIL: Oclgrind reports for {what}:\n{report[:6000]}")
            got, builds = traced(trace)
            # on the small device the pass-band words (2.6 KB) go to global memory, w3sinc's
            # (36 bytes) stay in constant memory
            if device and any(("-DRB_WORDS_GLOBAL" in o) != ("passband" in what) for _, o in builds):
                sys.exit(f"FAIL: {what}: the filter words' address space: {builds}")
            if not got and not args[0].startswith("/"):
                sys.exit(f"FAIL: {what}: no kernel launched")
            want = {k: c for k, c in (expect or {}).items() if c is not None}
            if want and dict(got) != want:
                sys.exit(f"FAIL: {what}: launches {dict(got)}, expected {want}")
            ran.update(got)
            print(f"ok {n}/{len(checks)}: {what}: {sum(got.values())} launches", flush=True)
        for t, kernel in UNIT_TESTS.items():  # the unit tests launch outside rb_cl_run_once
            ran[kernel] += 1
    missing = kernel_names() - set(ran)
    if missing:
        sys.exit(f"FAIL: kernels never run under Oclgrind: {', '.join(sorted(missing))}")
    print(f"Oclgrind: {len(checks)} runs, {sum(ran.values())} kernel launches, "
          f"{len(kernel_names())} kernels, no reports")


# OpenCL C 3.0 as a device without fp64 and images would compile it.
CL30_NO_FP64 = ["-cl-std=CL3.0", "-Xclang",
                "-cl-ext=-cl_khr_fp64,-__opencl_c_fp64,-__opencl_c_images,"
                "-cl_khr_3d_image_writes,-__opencl_c_3d_image_writes,-__opencl_c_read_write_images"]


def clang():
    for c in ["clang"] + [f"clang-{v}" for v in range(20, 13, -1)]:
        if shutil.which(c):
            return c
    sys.exit("FAIL: clang not found (apt-get install -y clang)")


def strict(reconbench):
    builds = set()
    with tempfile.TemporaryDirectory() as tmp:
        trace = os.path.join(tmp, "trace")
        env = dict(os.environ, RECONBENCH_TRACE=trace)
        for args, _ in commands(tmp):
            run([reconbench] + args, env, " ".join(args))
            builds.update(traced(trace)[1])
    cc, compiled, failed = clang(), 0, []
    base = [cc, "-x", "cl", "-fsyntax-only", "-Werror", "-Wall", "-Wextra", "-Xclang",
            "-finclude-default-header", "-I", KERNELS]
    for file, options in sorted(builds):
        opts = options.split()
        variants = [("CL1.2", ["-cl-std=CL1.2"] + opts)]
        if "-DRB_TEXTURE" not in options:  # a device without images refuses those programs
            no64 = [o for o in opts if o != "-DRB_FP64"]
            if "-DRB_FP64" in opts:
                no64.append("-cl-single-precision-constant")
            variants.append(("CL3.0 without fp64 and images", CL30_NO_FP64 + no64))
        for name, flags in variants:
            p = subprocess.run(base + flags + [os.path.join(KERNELS, file)], capture_output=True,
                               text=True)
            if p.returncode != 0:
                failed.append(f"{file} ({name}, {options}):\n{p.stderr[:3000]}")
            compiled += 1
    if failed:
        sys.exit(f"FAIL: {len(failed)} of {compiled} compiles:\n" + "\n".join(failed))
    files = {f for f, _ in builds}
    print(f"strict compile: {len(builds)} programs of {len(files)} files ({', '.join(sorted(files))}), "
          f"{compiled} compiles with {cc} -Werror -Wall -Wextra, clean")


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "oclgrind":
        oclgrind(sys.argv[2], sys.argv[3])
    elif len(sys.argv) >= 3 and sys.argv[1] == "strict":
        strict(sys.argv[2])
    else:
        sys.exit(__doc__)
