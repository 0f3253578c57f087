#!/bin/sh
# Prints the environment (NAME=value words, for env) under which this machine computes as one with
# an older x86-64 CPU would: the instruction sets one step below this CPU's, for numpy's own
# dispatch (NPY_DISABLE_CPU_FEATURES: what decides numpy's last bits), for the OpenBLAS inside
# numpy and scipy (OPENBLAS_CORETYPE) and for PoCL's kernels (POCL_KERNELLIB_NAME: the kernel
# library, and so the LLVM CPU its kernels are built for; PoCL keeps one cache entry a CPU).
# `make test-other-cpu` runs the tests and the quick study under it. Prints nothing elsewhere
# (another architecture: nothing to step down to).
flags=$(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null)
has() { case " $flags " in *" $1 "*) return 0 ;; esac; return 1; }
# numpy 1.26's AVX-512 dispatch targets (AVX512F alone leaves AVX512_SKX and later on; a name it
# does not know, as AVX512_SPR, is an ImportWarning)
avx512=AVX512F,AVX512CD,AVX512_KNL,AVX512_KNM,AVX512_SKX,AVX512_CLX,AVX512_CNL,AVX512_ICL
if has avx512f; then
    echo "NPY_DISABLE_CPU_FEATURES=$avx512 OPENBLAS_CORETYPE=Haswell POCL_KERNELLIB_NAME=avx2"
elif has avx2; then
    echo "NPY_DISABLE_CPU_FEATURES=AVX2,FMA3,$avx512 OPENBLAS_CORETYPE=Sandybridge POCL_KERNELLIB_NAME=avx"
elif has sse4_1; then
    echo "NPY_DISABLE_CPU_FEATURES=SSE41,SSE42,POPCNT,AVX,F16C,FMA3,AVX2,$avx512 OPENBLAS_CORETYPE=Core2" \
        "POCL_KERNELLIB_NAME=ssse3"
fi
