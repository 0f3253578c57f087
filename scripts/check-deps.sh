#!/bin/sh
# scripts/check-deps.sh [CHECK]: exit 0 when everything the build needs (no argument) or the
# check CHECK needs (oclgrind, strict, fuzz, slurm: the make targets test-oclgrind,
# test-strict, fuzz, test-slurm) is present, else name the first missing one.
# scripts/install-deps.sh takes the same argument and installs what is missing.
missing() { echo "missing: $1" >&2; exit 1; }
tools() { for tool in "$@"; do command -v "$tool" >/dev/null 2>&1 || missing "$tool"; done; }
case ${1:-build} in
build)
    tools meson ninja pkg-config ld cc python3
    for lib in OpenCL libpng cmocka zlib; do
        pkg-config --exists "$lib" || missing "$lib (pkg-config)"
    done
    [ -f /usr/include/CL/cl.h ] || missing "OpenCL headers"
    [ -f /usr/include/glpk.h ] || missing "GLPK (libglpk-dev)"
    [ -f /usr/include/zfp.h ] || missing "ZFP (libzfp-dev)"
    ls /etc/OpenCL/vendors/*.icd >/dev/null 2>&1 || missing "an OpenCL driver (ICD)"
    ;;
oclgrind) tools oclgrind ;;
strict) tools clang ;;
fuzz)
    tools clang
    tmp=$(mktemp -d) || exit 1
    trap 'rm -rf "$tmp"' EXIT
    printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { return d && n; }\n' > "$tmp/f.c"
    clang -fsanitize=fuzzer,address,undefined "$tmp/f.c" -o "$tmp/f" >/dev/null 2>&1 ||
        missing "clang's sanitizer and libFuzzer runtime (libclang-rt-$(clang -dumpversion | cut -d. -f1)-dev)"
    printf '#include <omp.h>\nint main(void) { return omp_get_max_threads() < 1; }\n' > "$tmp/o.c"
    clang -fopenmp "$tmp/o.c" -o "$tmp/o" >/dev/null 2>&1 || missing "clang's OpenMP (libomp-dev)"
    ;;
slurm) tools munged slurmctld slurmd sbatch sinfo ;;
*) echo "usage: scripts/check-deps.sh [oclgrind|strict|fuzz|slurm]" >&2; exit 2 ;;
esac
