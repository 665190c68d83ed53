#!/bin/sh
# test_ssim.sh: eawdiff's SSIM against scikit-image's (Wang et al. 2004 settings) to 1e-4.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY -c 'import skimage.metrics' 2>/dev/null || skip "needs python3-skimage for /usr/bin/python3"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
D=$ROOT/tests/data

# ours: eawdiff ARGS... ; theirs: skimage on the same pixels (clamped, or sRGB-encoded)
check() { # label, transform (clamp|srgb), crop (x,y,w,h or -), ref, test, eawdiff args...
    label=$1 tf=$2 crop=$3 r=$4 t=$5
    shift 5
    "$EAWDIFF" --json --no-flip "$@" "$r" "$t" >out.json || { fail "$label: eawdiff exit $?"; return; }
    if $PY - "$r" "$t" "$tf" "$crop" <<'PYEOF'; then ok "$label"; else fail "$label"; fi
import json, sys
import numpy as np
import OpenImageIO as oiio
from skimage.metrics import structural_similarity
ours = json.load(open("out.json"))["tests"][0]
def load(path, chans):
    buf = oiio.ImageBuf(path)
    names = buf.spec().channelnames
    idx = [names.index(c) for c in chans]
    return buf.get_pixels(oiio.FLOAT)[:, :, idx].astype(np.float64)
chans = ours["channels"]
a, b = load(sys.argv[1], chans), load(sys.argv[2], chans)
if sys.argv[4] != "-":
    x, y, w, h = map(int, sys.argv[4].split(","))
    a, b = a[y:y + h, x:x + w], b[y:y + h, x:x + w]
def srgb(v):
    v = np.clip(v, 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
f = srgb if sys.argv[3] == "srgb" else (lambda v: np.clip(v, 0, 1))
a, b = f(a), f(b)
theirs = structural_similarity(a, b, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
                               data_range=1.0, channel_axis=2, K1=0.01, K2=0.03)
print("SSIM eawdiff %.8f  skimage %.8f  diff %.2e" % (ours["ssim"], theirs, abs(ours["ssim"] - theirs)))
sys.exit(0 if abs(ours["ssim"] - theirs) <= 1e-4 else 1)
PYEOF
}

check "noisy, clamped" clamp - ref.exr noisy.exr
check "half, clamped" clamp - ref.exr half.exr
check "offset, clamped" clamp - ref.exr offset.exr
check "crop 5,6,30,20" clamp 5,6,30,20 ref.exr noisy.exr --crop 5,6,30,20
check "built-in sRGB display" srgb - ref.exr noisy.exr --display sRGB
check "crop and built-in sRGB" srgb 5,6,30,20 ref.exr noisy.exr --crop 5,6,30,20 --display sRGB
check "Blender fixtures" clamp - "$D/blender34_ref.exr" "$D/blender34_4spp.exr"
check "Blender fixtures, sRGB" srgb - "$D/blender34_ref.exr" "$D/blender34_4spp.exr" --display sRGB
check "Blender DiffDir pass" clamp - "$D/blender34_ref.exr" "$D/blender34_4spp.exr" --channels DiffDir
finish
