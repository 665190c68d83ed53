#!/bin/sh
# tests/auto/test_albedo_guard.sh: auto mode does not demodulate by an albedo that does not
# explain the colour (a uniform random --albedo-file): one warning line, albedo_rejected in
# --json, and the colour bit for bit as with no albedo at all; --force-albedo demodulates anyway
# and shows what the guard prevents (the colour's mean moves); the traced albedo passes the test.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "needs eawtrace"
"$EAWTRACE" -q --scene box --size 64x64 --spp 4 --seed 7 -o in.exr || fail "trace input"
$PY - <<'PY' || fail "make the inputs"
import OpenImageIO as oiio, numpy as np
b = oiio.ImageBuf("in.exr")
names = list(b.spec().channelnames)
px = b.get_pixels(oiio.FLOAT)
keep = [i for i, n in enumerate(names) if "Albedo" not in n and "DiffCol" not in n]
s = oiio.ImageSpec(64, 64, len(keep), oiio.FLOAT)
s.channelnames = tuple(names[i] for i in keep)
o = oiio.ImageOutput.create("noalb.exr")
assert o.open("noalb.exr", s) and o.write_image(np.ascontiguousarray(px[:, :, keep]))
o.close()
s = oiio.ImageSpec(64, 64, 3, oiio.FLOAT)
s.channelnames = ("R", "G", "B")
o = oiio.ImageOutput.create("rand.exr")
assert o.open("rand.exr", s)
assert o.write_image(np.random.default_rng(3).random((64, 64, 3), dtype=np.float32))
o.close()
PY
albedo() { printf '%s\n' "$OUT" | $PY -c "import json,sys; a=json.loads(sys.stdin.readline())['auto']; print(a['albedo_rejected'], a['albedo_detail'] $1)"; }

expect_exit 0 "$EAWDENOISE" in.exr -o real.exr --only-color --json && ok "traced albedo runs"
case $OUT in *warning*) fail "warning with the traced albedo: $OUT" ;; esac
[ "$(albedo '<= 1.1')" = "False True" ] && ok "traced albedo used (detail ratio <= 1.1)" ||
    fail "traced albedo: $(albedo '')"

expect_exit 0 "$EAWDENOISE" noalb.exr -o none.exr --only-color && ok "no albedo runs"
"$EAWDENOISE" noalb.exr --albedo-file rand.exr -o guard.exr --only-color --json >json.txt 2>err.txt ||
    fail "random albedo: exit $?"
OUT=$(cat json.txt)
[ "$(albedo '> 1.1')" = "True True" ] && ok "random albedo rejected (detail ratio > 1.1)" ||
    fail "random albedo: $(albedo '')"
OUT=$(cat err.txt)
expect_msg "eawdenoise: warning: noalb.exr: the albedo (R, G, B in rand.exr) does not explain the colour (its relative detail is " &&
    expect_msg "x with it, more than 1.10x): not demodulated; --force-albedo uses it anyway" &&
    ok "warning names the albedo and the override"
[ "$(wc -l <err.txt)" -eq 1 ] || fail "more than the one warning line: $OUT"
expect_exit 0 "$EAWDENOISE" -q noalb.exr --albedo-file rand.exr -o quiet.exr --only-color &&
    [ -z "$OUT" ] && ok "-q: no warning" || fail "-q printed: $OUT"
expect_exit 0 "$EAWDENOISE" noalb.exr --albedo-file rand.exr -o forced.exr --only-color --force-albedo &&
    ok "--force-albedo runs"
case $OUT in *warning*) fail "warning with --force-albedo: $OUT" ;; esac
cp noalb.exr seq_0001.exr && cp noalb.exr seq_0002.exr || fail "copy frames"
expect_exit 0 "$EAWDENOISE" seq_####.exr --frames 1-2 --albedo-file rand.exr -o out_####.exr --only-color &&
    [ "$(printf '%s\n' "$OUT" | grep -c '^eawdenoise: warning: seq_000[12].exr: the albedo (R, G, B in rand.exr) does not explain')" -eq 2 ] &&
    ok "a sequence warns once per frame" || fail "sequence warnings: $OUT"
expect_exit 2 "$EAWDENOISE" noalb.exr --albedo-file rand.exr -o x.exr --force-albedo --mode literal &&
    expect_msg "eawdenoise: --force-albedo is an auto-mode option: it does nothing with --mode literal" &&
    ok "--force-albedo refused in literal mode"

$PY - <<'PY' && ok "rejected = no albedo bit for bit; forced moves the mean, rejected does not" || fail "guard pixels"
import OpenImageIO as oiio, numpy as np
def col(p):
    b = oiio.ImageBuf(p)
    n = list(b.spec().channelnames)
    px = b.get_pixels(oiio.FLOAT)
    return np.stack([px[:, :, n.index("ViewLayer.Combined." + c)] for c in "RGB"])
i, none, guard, forced = (col(p) for p in ("noalb.exr", "none.exr", "guard.exr", "forced.exr"))
assert np.array_equal(guard, none)
mg, mf = guard.mean() / i.mean(), forced.mean() / i.mean()
print("mean over the input's: rejected %.4f, forced %.4f" % (mg, mf))
assert abs(mg - 1) < 0.03, mg
assert abs(mf - 1) > 0.1, mf
PY
finish
