#!/bin/sh
# test_fast.sh: the fast path (scalar, AVX2, AVX-512, auto) against the independent numpy
# evaluation of the filter contract; bit-identical output for 1, 2 and 3 threads, and between
# AVX2 and AVX-512 (both use FMA); the scalar kernel's bound is the same 1e-5 x range.
. "$ROOT/tests/lib.sh"
"$PY" -c 'import numpy' 2>/dev/null || skip "needs /usr/bin/python3 with numpy"
${CC:-cc} ${CFLAGS_T:-} -I"$ROOT/src" -o driver "$ROOT/tests/atrous/driver.c" "$BUILD/libeaw.a" \
    ${LDLIBS_T:-} || { echo "driver does not build"; exit 1; }
chk="$ROOT/tests/atrous/check_filter.py"
"$PY" "$chk" ./driver scalar,avx2,avx512,auto 2 scalar:1,scalar:2,scalar:3 ||
    fail "fast scalar vs numpy; scalar over 1-3 threads"
"$PY" "$chk" ./driver avx512 1 avx2:1,avx2:2,avx2:3,avx512:1,avx512:2,avx512:3,auto:2 ||
    fail "AVX2 and AVX-512 over 1-3 threads"
finish
