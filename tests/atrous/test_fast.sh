#!/bin/sh
# test_fast.sh: the fast path (scalar, AVX2, AVX-512, auto) against the independent numpy
# evaluation of the filter contract; bit-identical output for 1, 2 and 3 threads, and between
# AVX2 and AVX-512 (both use FMA); the scalar kernel (no FMA) is held to the same 1e-5 x range.
. "$ROOT/tests/lib.sh"
"$PY" -c 'import numpy' 2>/dev/null || skip "needs /usr/bin/python3 with numpy"
# Many short parallel regions on a shared machine: sleeping, not spinning, OpenMP workers.
export OMP_WAIT_POLICY=passive
${CC:-cc} ${CFLAGS_T:-} -I"$ROOT/src" -o driver "$ROOT/tests/atrous/driver.c" "$BUILD/libeaw.a" \
    ${LDLIBS_T:-} || { echo "driver does not build"; exit 1; }
"$PY" "$ROOT/tests/atrous/check_filter.py" ./driver scalar,avx2,avx512,auto 2 \
    avx2:1,avx2:2,avx2:3,avx512:1,avx512:2,avx512:3,auto:2/scalar:1,scalar:2,scalar:3 ||
    fail "fast path"
finish
