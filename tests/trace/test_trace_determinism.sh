#!/bin/sh
# test_trace_determinism.sh: same seed gives the same bytes (twice, 1 vs 2 threads); other seeds differ.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "no $EAWTRACE"
for scene in box glossy atrium; do
    args="--scene $scene --size 40x24 --spp 3 --seed 42 -q"
    "$EAWTRACE" $args -o a.exr || fail "$scene: render failed"
    "$EAWTRACE" $args -o b.exr || fail "$scene: render failed"
    cmp -s a.exr b.exr && ok "$scene: two runs byte-identical" || fail "$scene: two runs differ"
    OMP_NUM_THREADS=1 "$EAWTRACE" $args -o t1.exr
    OMP_NUM_THREADS=2 "$EAWTRACE" $args -o t2.exr
    "$EAWTRACE" $args --threads 3 -o t3.exr
    cmp -s t1.exr t2.exr && cmp -s t1.exr t3.exr && cmp -s t1.exr a.exr &&
        ok "$scene: 1, 2 and 3 threads byte-identical" || fail "$scene: output depends on threads"
    "$EAWTRACE" --scene $scene --size 40x24 --spp 3 --seed 43 -q -o c.exr
    cmp -s a.exr c.exr && fail "$scene: seeds 42 and 43 give the same file"
    $PY "$ROOT/tests/trace/trace_check.py" differ a.exr c.exr || fail "$scene: seed 43 is not different noise"
done
finish
