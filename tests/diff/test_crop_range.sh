#!/bin/sh
# test_crop_range.sh: --crop numbers out of int range are a usage error (never wrapped), a region
# near INT_MAX is "not inside" (it crashed: X + W overflowed), the edges of the image still work.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
mkdir keep && cp ref.exr noisy.exr dwref.exr dw.exr keep/
H="; see 'eawdiff --help'"
# refused MESSAGE REF TEST CROP: exit 2, exactly MESSAGE, no picture, inputs unchanged.
refused() {
    msg=$1 r=$2 t=$3 c=$4
    rm -f d.png # each case on its own, even after a failed one
    expect_exit 2 "$EAWDIFF" --no-ssim --no-flip --diff-image d.png --crop "$c" "$r" "$t" || return
    [ "$OUT" = "$msg" ] || { fail "--crop $c: said '$OUT', wanted '$msg'"; return; }
    [ ! -e d.png ] || { fail "--crop $c: d.png written"; rm -f d.png; return; }
    cmp -s "$r" "keep/$r" && cmp -s "$t" "keep/$t" || { fail "--crop $c: an input changed"; return; }
    ok "--crop $c: exit 2"
}
outside() { # crop [ref test window]
    refused "eawdiff: ${2:-ref.exr}: --crop $1 is not inside the data window ${4:-(0,0)-(47,39)}; give a region inside it" \
        "${2:-ref.exr}" "${3:-noisy.exr}" "$1"
}
range() { # crop field
    refused "eawdiff: --crop: '$2' in '$1' is out of range (X and Y from -2147483648 to 2147483647, W and H from 1 to 2147483647)$H" \
        ref.exr noisy.exr "$1"
}
form() { refused "eawdiff: --crop: '$1' is not X,Y,W,H with W and H at least 1$H" ref.exr noisy.exr "$1"; }

# These crashed (SIGSEGV): X + W, Y + H overflowed int in the inside check.
outside 2147483647,0,2,2
outside 0,2147483647,2,2
outside 1,0,2147483647,1
outside 0,1,1,2147483647
outside -2147483648,0,1,1
# the data window origin (5,7) is subtracted in 64 bits too
outside -2147483648,-2147483648,2147483647,2147483647 dwref.exr dw.exr "(5,7)-(52,46)"
outside 2147483647,7,1,1 dwref.exr dw.exr "(5,7)-(52,46)"
outside 0,0,48,40 dwref.exr dw.exr "(5,7)-(52,46)"
outside 0,0,49,40
outside 0,1,48,40
# Numbers beyond int were wrapped: 4294967297 compared a 1x1 region, 99999999999 became 1215752191.
range 0,0,4294967297,1 4294967297
range 99999999999,0,1,1 99999999999
range 0,-2147483649,1,1 -2147483649
range 0,0,1,2147483648 2147483648
range 0,0,1,99999999999999999999999 99999999999999999999999
form 0,0,0,1
form 0,0,1,-1
form 0,0,2,2x
form 1,2,3
form 1,2,3,4,5
form ,0,1,1

# The extremes that are inside still compare: the whole image, the last pixel, with an origin.
expect_exit 0 "$EAWDIFF" --no-ssim --no-flip --crop 0,0,48,40 ref.exr noisy.exr && ok "--crop 0,0,48,40"
"$EAWDIFF" --json --no-ssim --no-flip --crop 47,39,1,1 ref.exr noisy.exr >a.json || fail "last pixel exit $?"
"$EAWDIFF" --json --no-ssim --no-flip --crop 5,7,48,40 dwref.exr dw.exr >b.json || fail "origin exit $?"
$PY - <<'PYEOF' && ok "edge regions" || fail "edge regions"
import json
a, b = json.load(open("a.json")), json.load(open("b.json"))
assert a["region"] == {"x": 47, "y": 39, "w": 1, "h": 1} and a["tests"][0]["pixels"] == 1, a["region"]
assert b["region"] == {"x": 5, "y": 7, "w": 48, "h": 40} and b["tests"][0]["pixels"] == 48 * 40, b["region"]
PYEOF
finish
