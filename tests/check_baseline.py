#!/usr/bin/env python3
"""The like-for-like float loop of bench/baseline_omp.c (`openmp-float`) for every separable
family: driven over its protocol (src/study/baseline.h), each filter below is prepared for the
probe (value and gradient) and the value-only probe, and must be accepted (`ready`): the
baseline then has run the float loop at the first 4096 seeded points and found it within 2e-4
of max(1, |double|) of the double reconstruction (kernels/reconstruct.h, the shared reference,
at the lattice positions the float loop computed, each within 2e-4 of the exact one) in every
value and gradient component; the difference it reports must say so too. The list
holds a filter of every separable family `reconbench list` prints (a family added without a
float loop fails here), and the paths within them: each sinc window normalised by integral and
by sum, the B-splines of every degree plain and prefiltered, radii that are not whole (taps
beyond the support in some cells), the widest tap counts, a narrow Gaussian (its recurrence at
the ends of float's range). The float loop is no copy of the double one: its results differ
from it by float rounding, more than 0 (but for the nearest-neighbour B-spline of degree 0,
whose value is a sample and gradient 0 exactly). The spherical families and the texture unit's
weights are declined, saying why.

usage: check_baseline.py RECONBENCH BASELINE_OMP"""
import re
import subprocess
import sys

BINARY, BASELINE = sys.argv[1], sys.argv[2]
POINTS, TOLERANCE = 4096, 2e-4
WINDOWS = ["lanczos", "kaiser", "hann", "hamming", "blackman", "blackman-harris", "nuttall",
           "blackman-nuttall", "welch", "cosine", "box"]
FILTERS = (["tent", "cubic:B=0,C=0.5", "cubic:B=0.5,C=0.85", "gauss", "gauss:sigma=0.1,r=3",
            "gauss:sigma=2,r=7", "cosbell", "cosbell:r=2", "wsinc:r=4", "wsinc:r=4.78",
            "passband:n=5,fm=0.3", "passband:n=9,fm=0.4", "omoms:n=3", "omoms:n=5", "spline16",
            "spline36", "spline64", "sinc:r=7", "sinc:r=2.5,window=kaiser,alpha=8,norm=sum"]
           + [f"bspline:n={n}{p}" for n in range(8) for p in ("", ",prefilter=yes")]
           + [f"sinc:r=3,window={w}{s}" for w in WINDOWS for s in ("", ",norm=sum")])
EXACT = {"bspline:n=0", "bspline:n=0,prefilter=yes"}  # the nearest sample, exactly
DECLINED = {"rcosbell": "spherical", "w3sinc:r=3": "spherical", "tent:weights=texture": "texture",
            "bspline:weights=8bit": "texture", "tent:weights=8bit": "texture"}


def separable_families():
    """The families `reconbench list` prints as separable (lines `name  title, separable, ...`)."""
    text = subprocess.run([BINARY, "list"], capture_output=True, text=True, check=True).stdout
    return {m.group(1) for m in re.finditer(r"^(\S+)\s+.*, separable, ", text, re.M)}


def family(spec):
    aliases = {"spline16": "spline", "spline36": "spline", "spline64": "spline"}
    name = spec.split(":")[0]
    return aliases.get(name, name)


def ask(specs):
    """Prepares each spec's two jobs in one baseline run: [(spec, job, answer line)] and stderr."""
    lines = "".join(f"prepare openmp-float {job} {spec} {POINTS}\n"
                    for spec in specs for job in ("probe", "probe-value"))
    run = subprocess.run([BASELINE], input=lines, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, f"baseline-omp exited {run.returncode}: {run.stderr}"
    answers = run.stdout.splitlines()
    assert answers[0].split() == ["implementations", "openmp", "openmp-float"], answers[0]
    jobs = [(spec, job) for spec in specs for job in ("probe", "probe-value")]
    assert len(answers) == 1 + len(jobs), answers
    return [(s, j, a) for (s, j), a in zip(jobs, answers[1:])], run.stderr


def main():
    missing = separable_families() - {family(s) for s in FILTERS}
    assert not missing, f"separable families without a filter here: {sorted(missing)}"
    for start in range(0, len(FILTERS), 20):  # a baseline holds at most 64 jobs
        batch = FILTERS[start:start + 20]
        answers, stderr = ask(batch)
        for spec, job, answer in answers:
            assert answer.startswith("ready "), f"{spec} {job}: {answer}"
            found = re.search(rf"openmp-float {job} {re.escape(spec)} ready \(\d+ threads; within "
                              r"(\S+) of the double loop\)", stderr)
            assert found, f"{spec} {job}: no difference reported in {stderr}"
            worst = float(found.group(1))
            assert worst <= TOLERANCE, f"{spec} {job}: {worst} from the double loop"
            assert worst > 0 or spec in EXACT, f"{spec} {job}: the double loop's results exactly"
    answers, _ = ask(list(DECLINED))
    for spec, job, answer in answers:
        assert answer.startswith("declined ") and DECLINED[spec] in answer, f"{spec} {job}: {answer}"
    print(f"openmp-float: {len(FILTERS)} filters of {len(separable_families())} separable families "
          f"ready for both jobs, within {TOLERANCE} of the double loop; {len(DECLINED)} declined")


if __name__ == "__main__":
    main()
