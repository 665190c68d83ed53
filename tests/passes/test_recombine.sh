#!/bin/sh
# tests/passes/test_recombine.sh: --passes recombines Blender's light passes into Combined by
# Blender's own formula. Checked (1) on Blender's files: its passes recombine to its Combined
# (which validates the formula passlib.py writes out), (2) on a noise-free synthetic frame whose
# passes are constant over the geometry, where the filter is the identity: the recombined
# Combined equals the input's, (3) on the noisy Blender frame: the output's denoised passes
# recombine to the output's Combined, alpha is the input's, and the result beats the input.
. "$ROOT/tests/lib.sh"
LIB=$ROOT/tests/passes/passlib.py
D=$ROOT/tests/data
$PY -c 'import OpenImageIO, numpy' 2>/dev/null || skip "needs python3-openimageio"

# (1) Blender 3.4's own passes: float files within half-float precision (2^-11 relative),
# the half file within 4 half ulps (each factor is rounded to half before the product).
for f in blender34_ref.exr blender34_4spp.exr blender34_volume_ref.exr blender34_volume_4spp.exr; do
    $PY "$LIB" closure "$D/$f" 4.9e-4 && ok "Blender formula closes on $f" || fail "closure $f"
done
$PY "$LIB" closure "$D/blender34_4spp_half.exr" 2e-3 && ok "closes on the half file" ||
    fail "closure half"

# (2) Noise-free synthetic input, identity filter: recombined Combined = input Combined.
$PY "$LIB" synth syn.exr glossind=const || fail "synth"
# Literal: a tight normal sigma keeps the sky (normal 0) out of the floor at every level.
expect_exit 0 "$EAWDENOISE" syn.exr -o lit.exr --passes --mode literal --sigma-normal 0.001 &&
    ok "literal --passes runs"
expect_exit 0 "$EAWDENOISE" syn.exr -o aut.exr --passes --mode auto && ok "auto --passes runs"
for m in lit aut; do
    $PY "$LIB" compare syn.exr $m.exr 1e-5 Combined && ok "$m: recombined = input Combined" ||
        fail "$m: recombination"
    $PY "$LIB" compare syn.exr $m.exr 1e-6 DiffDir,DiffInd,GlossDir,GlossInd,TransDir,TransInd &&
        ok "$m: constant passes unchanged" || fail "$m: passes changed"
    $PY "$LIB" compare syn.exr $m.exr 0 Combined.A,Emit,Env && ok "$m: alpha, Emit, Env as read" ||
        fail "$m: alpha/Emit/Env"
done

# (3) Noisy Blender frame: the written passes and Combined satisfy Blender's formula, and the
# result is better than the input against the 4096-spp reference.
in_rel=$("$EAWDIFF" --json --no-ssim --no-flip "$D/blender34_ref.exr" "$D/blender34_4spp.exr" |
    $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])') || fail "eawdiff"
for m in literal auto; do
    expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o b_$m.exr --passes --mode $m ||
        continue
    $PY "$LIB" closure b_$m.exr 1e-5 && ok "$m: output passes recombine to output Combined" ||
        fail "$m: output closure"
    $PY "$LIB" compare "$D/blender34_4spp.exr" b_$m.exr 0 Combined.A,Emit,Env,DiffCol,GlossCol &&
        ok "$m: alpha and the unfiltered passes as read" || fail "$m: alpha/Col changed"
    expect_exit 0 "$EAWDIFF" --fail "relmse=$in_rel" --no-ssim --no-flip "$D/blender34_ref.exr" \
        b_$m.exr && ok "$m: relMSE below the input's ($in_rel)"
done
# Blender's frame in a scattering world volume (VolumeDir, VolumeInd, no Col: added as they
# are): every pass recombines, VolumeDir is filtered, and in auto mode the result is below the
# input against the 256-spp render (measured 0.032 against 0.048; the colour alone 0.039).
V=$D/blender34_volume
vin=$("$EAWDIFF" --json --no-ssim --no-flip "${V}_ref.exr" "${V}_4spp.exr" |
    $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])') || fail "eawdiff"
for m in literal auto; do
    expect_exit 0 "$EAWDENOISE" "${V}_4spp.exr" -o v_$m.exr --passes --mode $m --json || continue
    printf '%s' "$OUT" | $PY -c 'import json,sys; p={x["name"]: x["status"] for x in json.load(sys.stdin)["passes"]["light"]}; assert p["VolumeDir"] == "filtered" and p["VolumeInd"] == "skipped-empty", p' &&
        ok "$m: VolumeDir filtered, VolumeInd (all zero) skipped" || fail "$m: volume pass status: $OUT"
    $PY "$LIB" closure v_$m.exr 1e-5 && ok "$m: volume output closes" || fail "$m: volume closure"
    $PY "$LIB" compare "${V}_4spp.exr" v_$m.exr 0 Combined.A,Emit,Env,DiffCol,GlossCol,TransCol &&
        ok "$m: volume frame's alpha and Col as read" || fail "$m: volume alpha/Col changed"
done
expect_exit 0 "$EAWDIFF" --fail "relmse=$($PY -c "print($vin * 0.8)")" --no-ssim --no-flip \
    "${V}_ref.exr" v_auto.exr && ok "auto: volume relMSE <= 0.8 input ($vin)"
# A traced frame with a variance AOV (auto mode shares it out to the passes): the output still
# recombines, and is well below the input against a 128-spp render (measured 0.18x).
if [ -x "$EAWTRACE" ]; then
    "$EAWTRACE" -q --scene box --size 64x64 --spp 4 --seed 4 -o tb.exr || fail "trace"
    "$EAWTRACE" -q --scene box --size 64x64 --spp 128 --seed 99 -o tbref.exr || fail "trace ref"
    expect_exit 0 "$EAWDENOISE" tb.exr -o tbp.exr --passes --mode auto || fail "traced --passes"
    $PY "$LIB" closure tbp.exr 1e-5 && ok "traced: output closes" || fail "traced: output closure"
    tr_rel=$("$EAWDIFF" --json --no-ssim --no-flip tbref.exr tb.exr |
        $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])')
    expect_exit 0 "$EAWDIFF" --fail "relmse=$($PY -c "print($tr_rel * 0.35)")" --no-ssim --no-flip \
        tbref.exr tbp.exr && ok "traced: relMSE <= 0.35 input ($tr_rel)"
fi
# --only-color: Combined (and alpha) alone, recombined.
expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o oc.exr --passes --mode auto --only-color &&
    ok "--only-color"
n=$(iinfo -v oc.exr 2>/dev/null | sed -n 's/.*channel list: //p')
[ "$n" = "ViewLayer.Combined.R, ViewLayer.Combined.G, ViewLayer.Combined.B, ViewLayer.Combined.A" ] ||
    [ "$n" = "ViewLayer.Combined.A, ViewLayer.Combined.B, ViewLayer.Combined.G, ViewLayer.Combined.R" ] ||
    fail "--only-color channels: $n"
$PY "$LIB" compare b_auto.exr oc.exr 0 Combined && ok "--only-color Combined = full output's" ||
    fail "--only-color differs"
finish
