#!/bin/sh
# test_pictures.sh: --diff-image and --montage PNGs open at the right size, the known-bad pixel is
# the hottest colour, NaN pixels are cyan, and the montage follows OCIO (Blender's Filmic).
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1

# noisy.exr has pixel (17,9) off by 3 in G: by far the largest mean |x - r| of the image.
"$EAWDIFF" --diff-image err.png --montage sheet.png ref.exr noisy.exr >/dev/null || fail "eawdiff exit $?"
"$EAWDIFF" --diff-image nanerr.png ref.exr nan.exr >/dev/null || fail "eawdiff nan exit $?"
"$EAWDIFF" --diff-image seq.png ref.exr noisy.exr offset.exr >/dev/null || fail "eawdiff seq exit $?"
"$EAWDIFF" --crop 10,5,20,12 --diff-image crop.png ref.exr noisy.exr >/dev/null || fail "crop exit $?"
$PY - <<'PYEOF' && ok "error maps" || fail "error maps"
import numpy as np
import OpenImageIO as oiio
def png(path):
    buf = oiio.ImageBuf(path)
    assert not buf.has_error, buf.geterror()
    return buf.get_pixels(oiio.UINT8).astype(int)
W, H = 48, 40
e = png("err.png")
# the map keeps its size at the top left, the legend (60 rows) below, width at least 320
assert e.shape == (H + 60, 320, 3), e.shape
m = e[:H, :W]
hottest = np.array([252, 253, 191])   # magma at 1.0 in 8 bits
assert (m[9, 17] == hottest).all(), m[9, 17]
lum = m.sum(axis=2)
assert lum[9, 17] == lum.max() and (lum == lum.max()).sum() == 1
# the legend bar runs from the coldest to the hottest colour
bar = e[H + 10, 8:312]
assert (abs(bar[0] - [0, 0, 4]) <= 1).all() and (bar[-1] == hottest).all(), (bar[0], bar[-1])
n = png("nanerr.png")[:H, :W]
cyan = np.array([0, 255, 255])
for (x, y) in ((3, 4), (30, 20), (31, 20)):
    assert (n[y, x] == cyan).all(), (x, y, n[y, x])
assert (n == cyan).all(axis=2).sum() == 3
for p in ("seq.1.png", "seq.2.png"):
    assert png(p).shape == (H + 60, 320, 3)
c = png("crop.png")
assert c.shape == (12 + 60, 320, 3)
assert (c[9 - 5, 17 - 10] == hottest).all()
s = png("sheet.png")
assert s.shape == (20 + H + 60, 320, 3), s.shape
assert (s[20 + 9, 2 * (W + 4) + 17] == hottest).all()
PYEOF

# Reference panel of the montage = OIIO's own OCIO display transform of the reference.
cmp_panel() { # config view png
    oiiotool ref.exr --colorconfig "$1" --ociodisplay sRGB "$2" -d uint8 -o want.png || { fail "oiiotool"; return; }
    $PY - "$3" <<'PYEOF' && ok "montage panel = oiiotool --ociodisplay sRGB $2" || fail "montage vs oiiotool $2"
import sys
import numpy as np
import OpenImageIO as oiio
got = oiio.ImageBuf(sys.argv[1]).get_pixels(oiio.UINT8).astype(int)[20:60, 0:48]
want = oiio.ImageBuf("want.png").get_pixels(oiio.UINT8).astype(int)
d = np.abs(got - want)
print("max difference", d.max(), "levels")
sys.exit(0 if d.max() <= 1 else 1)
PYEOF
}
BL=/usr/share/blender/datafiles/colormanagement/config.ocio
if [ -f "$BL" ]; then
    "$EAWDIFF" --ocio "$BL" --view Filmic --montage filmic.png ref.exr noisy.exr >/dev/null || fail "Filmic montage exit"
    cmp_panel "$BL" Filmic filmic.png
    "$EAWDIFF" --ocio "$BL" --view Standard --montage std.png ref.exr noisy.exr >/dev/null || fail "Standard montage exit"
    cmp_panel "$BL" Standard std.png
    # $OCIO is honoured for the montage
    OCIO=$BL "$EAWDIFF" --montage env.png ref.exr noisy.exr >/dev/null || fail "OCIO env exit"
    cmp -s env.png std.png && ok "\$OCIO gives the config's default view" || fail "\$OCIO montage differs from --view Standard"
else
    echo "no Blender config: Filmic montage not checked"
fi
# Without a config: the built-in sRGB of the clamped linear values.
env -u OCIO "$EAWDIFF" --montage builtin.png ref.exr noisy.exr >/dev/null || fail "built-in montage exit"
$PY - <<'PYEOF' && ok "built-in sRGB montage" || fail "built-in sRGB montage"
import numpy as np
import OpenImageIO as oiio
ref = oiio.ImageBuf("ref.exr").get_pixels(oiio.FLOAT).astype(np.float64)
v = np.clip(ref, 0, 1)
want = np.round(255 * np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055))
got = oiio.ImageBuf("builtin.png").get_pixels(oiio.UINT8).astype(int)[20:60, 0:48]
assert np.abs(got - want).max() <= 1, np.abs(got - want).max()
PYEOF
finish
