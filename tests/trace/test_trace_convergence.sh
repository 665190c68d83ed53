#!/bin/sh
# test_trace_convergence.sh: RMSE against a 4096-spp reference halves (+-20%) for each 4x spp.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "no $EAWTRACE"
"$EAWTRACE" --scene box --size 32x32 --spp 4096 --seed 1000 -q -o ref.exr || fail "reference"
groups=""
for spp in 4 16 64; do
    list=""
    for seed in 1 2 3 4; do
        "$EAWTRACE" --scene box --size 32x32 --spp $spp --seed $seed$spp -q -o in_${spp}_$seed.exr
        list="$list,in_${spp}_$seed.exr"
    done
    groups="$groups ${list#,}"
done
$PY "$ROOT/tests/trace/trace_check.py" convergence ref.exr $groups || fail "convergence"
finish
