#!/bin/sh
# scripts/device-check.sh DEVICE [OUT]: the tests and `make bench-quick` on one OpenCL device
# (a GPU, say), DEVICE its index in `reconbench devices` or a part of its name. What it finds
# goes to OUT (default build/device-check/): the device list, clinfo's report (the limits: fp64,
# images, constant buffer, work-group and local memory sizes), the test log, the quick study's
# results; the exit status is the first failure's.
set -u
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/device-check.sh DEVICE [OUT]" >&2; exit 2; }
out=${2:-build/device-check}
make all >/dev/null || exit 1
mkdir -p "$out"
build/reconbench devices > "$out/devices.txt" || exit 1
case $1 in
    *[!0-9]*) index=$(awk -v want="$1" 'NR > 1 && index($0, want) { print $1; exit }' "$out/devices.txt") ;;
    *) index=$1 ;;
esac
if [ -z "$index" ] || ! awk -v i="$index" 'NR > 1 && $1 == i { found = 1 } END { exit !found }' "$out/devices.txt"; then
    echo "device-check: no device '$1' in reconbench devices:" >&2
    cat "$out/devices.txt" >&2
    exit 2
fi
export RECONBENCH_DEVICE=$index
echo "device-check: device $index: $(awk -v i="$index" 'NR > 1 && $1 == i' "$out/devices.txt")"
command -v clinfo >/dev/null && clinfo > "$out/clinfo.txt" 2>&1
status=0
make test > "$out/test.log" 2>&1 || status=$?
echo "device-check: make test: $( [ $status -eq 0 ] && echo passed || echo "failed ($out/test.log)")"
if make bench-quick BUILD=build > "$out/bench-quick.log" 2>&1; then
    rm -rf "$out/results-quick" && cp -r build/results-quick "$out/results-quick"
    echo "device-check: make bench-quick: passed ($out/results-quick)"
else
    [ $status -ne 0 ] || status=1
    echo "device-check: make bench-quick: failed ($out/bench-quick.log)"
fi
exit $status
