#!/bin/sh
# test_reference.sh: the literal reference path (EAW_ISA_REFERENCE) against an independent numpy
# evaluation of the DESIGN filter contract, on small random, HDR, edge and non-finite images;
# identical bytes for 1 and 2 threads.
. "$ROOT/tests/lib.sh"
"$PY" -c 'import numpy' 2>/dev/null || skip "needs /usr/bin/python3 with numpy"
# Many short parallel regions on a shared machine: sleeping, not spinning, OpenMP workers.
export OMP_WAIT_POLICY=passive
${CC:-cc} ${CFLAGS_T:-} -I"$ROOT/src" -o driver "$ROOT/tests/atrous/driver.c" "$BUILD/libeaw.a" \
    ${LDLIBS_T:-} || { echo "driver does not build"; exit 1; }
"$PY" "$ROOT/tests/atrous/check_filter.py" ./driver reference 2 reference:1,reference:2 ||
    fail "reference vs numpy; 1 and 2 threads"
finish
