#!/bin/sh
# tests/auto/test_alpha.sh: --mode auto passes alpha-0 pixels through untouched (their colour is
# the input's bit for bit), counts them in --json, and still filters the others; with alpha 1
# everywhere nothing is passed through.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "needs eawtrace"
"$EAWTRACE" -q --scene box --size 64x64 --spp 4 --seed 7 -o in.exr || fail "trace input"
# Alpha 0 on a 10x12 block at (5,40); everything else alpha 1 (as traced).
$PY - in.exr holed.exr <<'PY' || fail "make the alpha-0 file"
import OpenImageIO as oiio, sys
b = oiio.ImageBuf(sys.argv[1])
names = list(b.spec().channelnames)
px = b.get_pixels(oiio.FLOAT)
px[40:52, 5:15, names.index("ViewLayer.Combined.A")] = 0.0
o = oiio.ImageBuf(b.spec())
o.set_pixels(oiio.ROI(), px)
o.write(sys.argv[2])
PY
expect_exit 0 "$EAWDENOISE" in.exr -o full.exr --mode auto --json && ok "alpha 1 runs"
printf '%s\n' "$OUT" | $PY -c 'import json,sys; j=json.load(sys.stdin); n=j["auto"]["skipped"]["alpha_zero_pixels"]; assert n == 0, n' ||
    fail "alpha 1 everywhere: alpha_zero_pixels not 0"
expect_exit 0 "$EAWDENOISE" holed.exr -o holed_out.exr --mode auto --json && ok "alpha 0 runs"
printf '%s\n' "$OUT" | $PY -c 'import json,sys; j=json.load(sys.stdin); n=j["auto"]["skipped"]["alpha_zero_pixels"]; assert n == 120, n' &&
    ok "alpha_zero_pixels = 120" || fail "alpha_zero_pixels: $OUT"
$PY - holed.exr holed_out.exr <<'PY' && ok "alpha-0 pixels bit-exact, the rest filtered" || fail "alpha-0 pass-through"
import OpenImageIO as oiio, numpy as np, sys
i, o = (oiio.ImageBuf(p) for p in sys.argv[1:3])
ni, no = list(i.spec().channelnames), list(o.spec().channelnames)
pi, po = (b.get_pixels(oiio.FLOAT) for b in (i, o))
hole = np.zeros(pi.shape[:2], bool)
hole[40:52, 5:15] = True
for c in "RGB":
    k = "ViewLayer.Combined." + c
    a, b = pi[:, :, ni.index(k)], po[:, :, no.index(k)]
    assert np.array_equal(a[hole], b[hole]), c
    # outside the hole the image was filtered (differs from the input somewhere)
    assert np.abs(a[~hole] - b[~hole]).max() > 0, c
PY
finish
