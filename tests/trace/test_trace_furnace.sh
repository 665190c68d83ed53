#!/bin/sh
# test_trace_furnace.sh: unbiasedness: furnace radiance Le/(1-rho), and 64 spp agrees with 1024 spp.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "no $EAWTRACE"
CHK="$PY $ROOT/tests/trace/trace_check.py"
for case in "0.5 1.0" "0.8 0.5" "0.3 2.0"; do
    set -- $case
    "$EAWTRACE" --scene furnace --scene-param rho=$1 --scene-param le=$2 --size 16x16 --spp 256 \
        --seed 11 -q -o f.exr || fail "furnace render failed"
    $CHK furnace f.exr $1 $2 || fail "furnace rho=$1 le=$2"
done
# Independent renders at 64 and 1024 spp of the box agree within their standard errors.
"$EAWTRACE" --scene box --size 16x16 --spp 64 --seed 3 -q -o m64.exr
"$EAWTRACE" --scene box --size 16x16 --spp 1024 --seed 4 -q -o m1024.exr
$CHK mean-match m64.exr m1024.exr || fail "64 spp vs 1024 spp"
finish
