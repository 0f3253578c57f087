#!/bin/sh
# Prints the name this system's PoCL gives its CPU driver, for POCL_DEVICES: "cpu" (PoCL 4 and
# later, as on Ubuntu 24.04) or "pthread" (PoCL 3, as on Debian 12); nothing when neither lists
# a device (no PoCL, or no clinfo to ask).
command -v clinfo >/dev/null 2>&1 || exit 0
for driver in cpu pthread; do
    if POCL_DEVICES=$driver clinfo -l 2>/dev/null | grep -q 'Device #'; then
        echo "$driver"
        exit 0
    fi
done
