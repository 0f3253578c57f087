#!/bin/sh
# Exit 0 when every build dependency is present, else name the first missing one.
for tool in meson ninja pkg-config ld cc python3; do
    command -v "$tool" >/dev/null 2>&1 || { echo "missing: $tool" >&2; exit 1; }
done
for lib in OpenCL libpng cmocka zlib; do
    pkg-config --exists "$lib" || { echo "missing: $lib (pkg-config)" >&2; exit 1; }
done
[ -f /usr/include/CL/cl.h ] || { echo "missing: OpenCL headers" >&2; exit 1; }
[ -f /usr/include/glpk.h ] || { echo "missing: GLPK (libglpk-dev)" >&2; exit 1; }
[ -f /usr/include/zfp.h ] || { echo "missing: ZFP (libzfp-dev)" >&2; exit 1; }
ls /etc/OpenCL/vendors/*.icd >/dev/null 2>&1 || { echo "missing: an OpenCL driver (ICD)" >&2; exit 1; }
