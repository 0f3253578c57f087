#!/bin/sh
# scripts/install-deps.sh [CHECK]: installs what reconbench needs to build, test and run (no
# argument), or what one further check needs (oclgrind, strict, fuzz, slurm: the make targets
# test-oclgrind, test-strict, fuzz, test-slurm), on Debian or Ubuntu. As root it runs apt-get;
# otherwise it prints the one command to run.
set -eu
case ${1:-build} in
build) PACKAGES="pocl-opencl-icd ocl-icd-opencl-dev opencl-headers libpng-dev libcmocka-dev libglpk-dev libzfp-dev zlib1g-dev meson \
ninja-build pkg-config binutils gcc make clinfo python3 python3-venv" ;;
oclgrind) PACKAGES="oclgrind" ;;
strict) PACKAGES="clang" ;;
# the sanitizers' and libFuzzer's runtime is the one of the clang installed (libclang-rt-14-dev
# for Debian 12's clang 14, libclang-rt-18-dev for Ubuntu 24.04's clang 18): named below
fuzz) PACKAGES="clang libomp-dev" ;;
slurm) PACKAGES="slurmctld slurmd slurm-client munge" ;;
*) echo "usage: scripts/install-deps.sh [oclgrind|strict|fuzz|slurm]" >&2; exit 2 ;;
esac
case ${1:-build} in build) what="build dependencies" ;; *) what="what the $1 check needs" ;; esac

clang_rt() { echo "libclang-rt-$(clang -dumpversion | cut -d. -f1)-dev"; }

if ! command -v apt-get >/dev/null 2>&1; then
    echo "reconbench: no apt-get here; install the equivalents of: $PACKAGES" >&2
    exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "reconbench: missing $what; run:" >&2
    if [ "${1:-}" = fuzz ]; then
        echo "  sudo apt-get install -y $PACKAGES && sudo apt-get install -y libclang-rt-\$(clang -dumpversion | cut -d. -f1)-dev" >&2
    else
        echo "  sudo apt-get install -y $PACKAGES" >&2
    fi
    exit 1
fi
echo "reconbench: installing $PACKAGES" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# shellcheck disable=SC2086
apt-get install -y -q $PACKAGES
if [ "${1:-}" = fuzz ]; then
    echo "reconbench: installing $(clang_rt)" >&2
    apt-get install -y -q "$(clang_rt)"
fi
