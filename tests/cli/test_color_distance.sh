#!/bin/sh
# test_color_distance.sh: --color-distance linear|log on the command line: usage errors (exit 2,
# no output), --help and -v show it, linear is the default bit for bit, log filters differently
# and reaches the same pixels through the reference path as through the fast path.
. "$ROOT/tests/lib.sh"
IN=$ROOT/tests/data/blender34_4spp.exr

expect_exit 2 "$EAWDENOISE" --color-distance cubic "$IN" -o bad.exr &&
    expect_msg "eawdenoise: --color-distance: 'cubic' is neither 'linear' nor 'log'"
[ -e bad.exr ] && fail "a usage error left bad.exr"
expect_exit 2 "$EAWDENOISE" --color-distance "$IN" -o bad.exr
expect_exit 2 "$EAWDENOISE" --mode auto --color-distance log "$IN" -o bad.exr &&
    expect_msg "eawdenoise: --color-distance is a literal-mode option: it needs --mode literal; see 'eawdenoise --help'"
# Auto is the CLI's default mode, so a literal option alone is refused rather than ignored.
expect_exit 2 "$EAWDENOISE" --color-distance log "$IN" -o bad.exr &&
    expect_msg "eawdenoise: --color-distance is a literal-mode option: add --mode literal (auto, the default, chooses its own sigmas; see --sigma-luminance); see 'eawdenoise --help'"
[ -e bad.exr ] && fail "a usage error left bad.exr"
expect_exit 0 "$EAWDENOISE" --help && expect_msg "--color-distance linear|log"

L="--mode literal"
expect_exit 0 "$EAWDENOISE" $L "$IN" -o default.exr
expect_exit 0 "$EAWDENOISE" $L --color-distance linear "$IN" -o linear.exr
cmp -s default.exr linear.exr || fail "--color-distance linear differs from the default"
expect_exit 0 "$EAWDENOISE" $L -v --colour-distance log --sigma-color 0.3 "$IN" -o log.exr &&
    expect_msg "colour distance log"
expect_exit 0 "$EAWDENOISE" $L --color-distance log --sigma-color 0.3 --isa reference "$IN" \
    -o logref.exr --json
printf '%s\n' "$OUT" | "$PY" -c 'import json,sys; j=json.load(sys.stdin); assert j["params"]["color_distance"] == "log", j["params"]' ||
    fail "--json does not report color_distance log"
expect_exit 0 "$EAWDENOISE" $L "$IN" -o default2.exr --json
printf '%s\n' "$OUT" | "$PY" -c 'import json,sys; j=json.load(sys.stdin); assert j["params"]["color_distance"] == "linear", j["params"]' ||
    fail "--json does not report color_distance linear"
expect_exit 0 "$EAWDENOISE" $L --sigma-color 0.3 "$IN" -o lin03.exr
# Log against linear at the same sigma: visibly different; fast against reference: within the
# documented 1e-5 of the image range (eawdiff's max absolute difference, range about 4.3).
"$PY" - log.exr logref.exr lin03.exr <<'PYEOF' || fail "log distance output check"
import sys
import OpenImageIO as oiio
import numpy as np
a, r, l = (oiio.ImageBuf(f).get_pixels(oiio.FLOAT) for f in sys.argv[1:4])
def rgb(b, name):
    spec = oiio.ImageBuf(name).spec()
    idx = [spec.channelnames.index("ViewLayer.Combined." + c) for c in "RGB"]
    return b[..., idx].astype(np.float64)
a, r, l = rgb(a, sys.argv[1]), rgb(r, sys.argv[2]), rgb(l, sys.argv[3])
rng = r.max() - r.min()
fast_ref = np.abs(a - r).max()
log_lin = np.abs(a - l).max()
print(f"fast vs reference {fast_ref:.3g} (range {rng:.3g}); log vs linear {log_lin:.3g}")
sys.exit(0 if fast_ref <= 1e-5 * rng and log_lin > 1e-2 * rng else 1)
PYEOF
finish
