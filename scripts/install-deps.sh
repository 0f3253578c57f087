#!/bin/sh
# Installs what reconbench needs to build, test and run on Debian or Ubuntu. As root it runs
# apt-get; otherwise it prints the one command to run.
set -eu
PACKAGES="pocl-opencl-icd ocl-icd-opencl-dev opencl-headers libpng-dev libcmocka-dev libglpk-dev libzfp-dev zlib1g-dev meson \
ninja-build pkg-config binutils gcc make clinfo python3 python3-venv"

if ! command -v apt-get >/dev/null 2>&1; then
    echo "reconbench: no apt-get here; install the equivalents of: $PACKAGES" >&2
    exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "reconbench: missing build dependencies; run:" >&2
    echo "  sudo apt-get install -y $PACKAGES" >&2
    exit 1
fi
echo "reconbench: installing $PACKAGES" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# shellcheck disable=SC2086
apt-get install -y -q $PACKAGES
