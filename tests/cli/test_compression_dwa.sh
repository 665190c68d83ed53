# test_compression_dwa.sh: --compression dwaa/dwab cannot be written with OpenEXRCore 3.1: a
# usage error (exit 2) at argument parsing, for a single file and a sequence alike, nothing
# written; DWAA inputs are still read; --help says so.
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/cli/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
$PY - <<'PY' || { echo "cannot make a DWAA input"; exit 1; }
import numpy as np, OpenImageIO as oiio
spec = oiio.ImageSpec(40, 24, 3, oiio.HALF)
spec.attribute("compression", "dwaa")
o = oiio.ImageOutput.create("dwa_in.exr")
assert o.open("dwa_in.exr", spec), oiio.geterror()
assert o.write_image(np.random.default_rng(3).random((24, 40, 3), dtype=np.float32))
o.close()
PY
mkdir seq o
for i in 1 2; do cp generic.exr seq/f_$i.exr; done
sum0=$(cat generic.exr dwa_in.exr seq/* | md5sum)

refused() { # MESSAGE args...: exactly MESSAGE, exit 2, nothing in o/
    _want=$1; shift
    if expect_exit 2 "$EAWDENOISE" "$@"; then
        [ "$OUT" = "$_want" ] || fail "wanted exactly '$_want', got '$OUT'"
    fi
    [ -z "$(ls -A o)" ] || fail "a refused run wrote $(ls -A o): $*"
    return 0
}
why="compression cannot be written by OpenEXRCore 3.1; use zip or piz; see 'eawdenoise --help'"
refused "eawdenoise: --compression dwaa: DWAA $why" generic.exr -o o/d.exr --compression dwaa
refused "eawdenoise: --compression DWAB: DWAB $why" generic.exr -o o/d.exr --compression DWAB
refused "eawdenoise: --compression dwab: DWAB $why" 'seq/f_%d.exr' -o 'o/s_%d.exr' --compression dwab
refused "eawdenoise: --compression dwaa: DWAA $why" dwa_in.exr -o o/d.exr --compression dwaa
refused "eawdenoise: --compression: unknown compression 'lzw' (known: none, rle, zips, zip, piz, pxr24, b44, b44a); see 'eawdenoise --help'" \
    generic.exr -o o/d.exr --compression lzw
[ "$(cat generic.exr dwa_in.exr seq/* | md5sum)" = "$sum0" ] || fail "an input changed"

# A DWAA input is read and written with a compression that can be written.
expect_exit 0 "$EAWDENOISE" dwa_in.exr -o o/from_dwa.exr && [ -s o/from_dwa.exr ] ||
    fail "DWAA input: $OUT"
expect_exit 0 "$EAWDENOISE" generic.exr -o o/piz.exr --compression piz && [ -s o/piz.exr ] ||
    fail "--compression piz: $OUT"

# --help lists only what can be written and says why DWA is not there.
help=$("$EAWDENOISE" --help)
echo "$help" | grep -- '--compression C' | grep -qi dwa && fail "--help offers DWA compression"
case $help in *"DWAA/DWAB inputs are read, but OpenEXR 3.1 cannot"*) ;;
    *) fail "--help does not explain DWAA/DWAB" ;; esac
finish
