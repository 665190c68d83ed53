#!/bin/sh
# tests/auto/test_cli.sh: --mode auto end to end on a small traced frame: it denoises (relMSE
# well below the input's, checked by eawdiff against a high-spp render), reports its choices in
# --json, keeps background pixels bit-exact, and --levels auto reports the levels it ran.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "needs eawtrace"
"$EAWTRACE" -q --scene sky --size 64x64 --spp 4 --seed 4 -o in.exr || fail "trace input"
"$EAWTRACE" -q --scene box --size 64x64 --spp 4 --seed 4 -o box.exr || fail "trace box"
"$EAWTRACE" -q --scene box --size 64x64 --spp 256 --seed 99 -o boxref.exr || fail "trace box reference"

expect_exit 0 "$EAWDENOISE" in.exr -o auto.exr --mode auto --json && ok "auto runs"
printf '%s\n' "$OUT" >auto.json
$PY - auto.json <<'PY' || fail "json"
import json, sys
j = json.load(open(sys.argv[1]))
a = j["auto"]
assert j["params"]["mode"] == "auto", j["params"]
assert a["variance"] == "aov", a
assert a["position_footprint"] > 0, a
assert a["skipped"]["background_pixels"] > 0, a
assert j["levels_run"] == 5, j
# The thread count the filter ran with: 64x64 is under EAW_PIXELS_PER_THREAD, so one (not 0).
assert j["params"]["threads"] == 1, j["params"]
PY
expect_exit 0 "$EAWDENOISE" in.exr -o j3.exr --mode auto -j 3 --json &&
    printf '%s\n' "$OUT" | $PY -c 'import json,sys; t=json.load(sys.stdin)["params"]["threads"]; assert t == 3, t' &&
    ok "json threads: an explicit -j 3 is reported" || fail "json threads with -j 3"
# Denoised: relMSE at most 0.35x the input's (measured 0.19x on this 64x64 box at 4 spp).
expect_exit 0 "$EAWDENOISE" box.exr -o boxauto.exr --mode auto || fail "auto on box"
in_rel=$("$EAWDIFF" --json --no-ssim --no-flip boxref.exr box.exr | $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])' 2>/dev/null) || fail "eawdiff input"
expect_exit 0 "$EAWDIFF" --fail "relmse=$($PY -c "print($in_rel * 0.35)")" --no-ssim --no-flip boxref.exr boxauto.exr && ok "auto relMSE <= 0.35 input ($in_rel)"
# Background (Depth >= 1e9) passes through bit-exact.
$PY - in.exr auto.exr <<'PY' || fail "background not passed through"
import OpenImageIO as oiio, numpy as np, sys
a = oiio.ImageBuf(sys.argv[1]); b = oiio.ImageBuf(sys.argv[2])
na = list(a.spec().channelnames); nb = list(b.spec().channelnames)
pa = a.get_pixels(oiio.FLOAT); pb = b.get_pixels(oiio.FLOAT)
bg = pa[:, :, na.index("ViewLayer.Depth.Z")] >= 1e9
assert bg.sum() > 0
for c in "RGB":
    k = "ViewLayer.Combined." + c
    assert np.array_equal(pa[:, :, na.index(k)][bg], pb[:, :, nb.index(k)][bg])
PY
expect_exit 0 "$EAWDENOISE" in.exr -o lauto.exr --mode auto --levels auto --json && ok "levels auto"
printf '%s\n' "$OUT" | $PY -c 'import json,sys; j=json.load(sys.stdin); assert 1 <= j["levels_run"] <= 8 and j["auto"]["levels_auto"], j' || fail "levels auto json"
# --no-skip turns off auto mode's skips and --passes' empty-pass skip; literal mode alone has none.
expect_exit 2 "$EAWDENOISE" box.exr -o ns.exr --mode literal --no-skip &&
    expect_msg "eawdenoise: --no-skip does nothing with --mode literal (it turns off auto mode's skips, and with --passes the skip of empty passes); see 'eawdenoise --help'"
[ ! -e ns.exr ] || fail "a refused --no-skip run wrote its output"
expect_exit 0 "$EAWDENOISE" box.exr -o ns.exr --mode literal --no-skip --passes && ok "--no-skip with --passes in literal mode"
expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --mode bogus && expect_msg "known: literal, auto"
expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --mode auto --variance-estimator foo && expect_msg "moments"
finish
