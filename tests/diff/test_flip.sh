#!/bin/sh
# test_flip.sh: eawdiff's LDR-FLIP against a second implementation (tests/diff/flip_ref.py).
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY -c 'import scipy.ndimage' 2>/dev/null || skip "needs python3-scipy for /usr/bin/python3"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
D=$ROOT/tests/data
check() { # label, ref, test, eawdiff args...
    label=$1 r=$2 t=$3
    shift 3
    "$EAWDIFF" --json --no-ssim "$@" "$r" "$t" >out.json || { fail "$label: eawdiff exit $?"; return; }
    if PYTHONPATH="$ROOT/tests/diff" $PY - "$r" "$t" <<'PYEOF'; then ok "$label"; else fail "$label"; fi
import json, sys
import numpy as np
import OpenImageIO as oiio
from flip_ref import flip
o = json.load(open("out.json"))
ours = o["tests"][0]
def load(path):
    buf = oiio.ImageBuf(path)
    idx = [buf.spec().channelnames.index(c) for c in ours["channels"]]
    return buf.get_pixels(oiio.FLOAT)[:, :, idx].astype(np.float64)
def srgb(v):
    v = np.clip(v, 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
a, b = load(sys.argv[1]), load(sys.argv[2])
# eawdiff leaves a pixel out when a sample of either image is NaN or Inf, and filters it as black
ok = np.isfinite(a).all(-1) & np.isfinite(b).all(-1)
a, b = srgb(a), srgb(b)
a[~ok], b[~ok] = 0, 0
assert ours["used"] == ok.sum(), (ours["used"], ok.sum())
theirs = flip(a, b, o["ppd"])[ok].mean()
print("FLIP eawdiff %.8f  flip_ref %.8f  diff %.2e" % (ours["flip"], theirs, abs(ours["flip"] - theirs)))
sys.exit(0 if abs(ours["flip"] - theirs) <= 2e-5 else 1)
PYEOF
}
check "noisy" ref.exr noisy.exr
check "offset" ref.exr offset.exr
check "NaN/Inf pixels excluded" ref.exr nan.exr
check "ppd 30" ref.exr noisy.exr --ppd 30
check "Blender fixtures" "$D/blender34_ref.exr" "$D/blender34_4spp.exr"
finish
