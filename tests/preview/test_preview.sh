# test_preview.sh: --preview through Blender's Filmic view matches ocioconvert (opencolorio-tools)
# on the same image within 1/255; --preview-compare; built-in sRGB; sequences; errors.
. "$ROOT/tests/lib.sh"
CFG=/usr/share/blender/datafiles/colormanagement/config.ocio
F="$PY $ROOT/tests/formats/fmt.py"
unset OCIO
$PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt
c, n, a = fmt.scene(); fmt.write_oiio('in.exr', c * 2); fmt.write_oiio('n.exr', n)" ||
    { echo "cannot make inputs"; exit 1; }

# within PNG REF[.EXR] [X0]: the preview's panel from column X0 equals the float reference
# (clamped to [0,1]) within 1/255 everywhere; prints the largest difference in 1/255 units.
within() {
    $PY - "$@" <<'PYEOF'
import os, sys; sys.path.insert(0, os.environ['ROOT'] + '/tests/formats')
import fmt, numpy as np
png, ref = sys.argv[1], sys.argv[2]
x0 = int(sys.argv[3]) if len(sys.argv) > 3 else 0
p, spec = fmt.read_oiio(png)
r = np.clip(fmt.read_oiio(ref, ["R", "G", "B"])[0], 0, 1)
assert spec.format == "uint8", spec.format
p = p[:, x0:x0 + r.shape[1], :3]
d = float(np.max(np.abs(p.astype(np.float64) - r))) * 255
print("%s vs %s: max difference %.3f/255" % (png, ref, d))
sys.exit(0 if p.shape == r.shape and d <= 1.0 + 1e-6 else 1)
PYEOF
}

if [ -f "$CFG" ] && command -v ocioconvert >/dev/null; then
    expect_exit 0 "$EAWDENOISE" in.exr --normal-file n.exr -o out.exr --preview p.png \
        --ocio "$CFG" --display sRGB --view Filmic &&
        OCIO=$CFG ocioconvert --view out.exr Linear want.exr sRGB Filmic >/dev/null &&
        within p.png want.exr && ok "Filmic preview = ocioconvert of the output within 1/255" ||
        fail "Filmic preview differs from ocioconvert"
    # Side by side: noisy (the input) | denoised (the output), each through the view.
    expect_exit 0 "$EAWDENOISE" in.exr --normal-file n.exr -o out2.exr --preview pc.png \
        --preview-compare --ocio "$CFG" --view Filmic &&
        OCIO=$CFG ocioconvert --view in.exr Linear want_in.exr sRGB Filmic >/dev/null &&
        within pc.png want_in.exr 0 && within pc.png want.exr 48 &&
        ok "--preview-compare: noisy | denoised" || fail "--preview-compare panels"
    [ "$(iinfo pc.png | sed 's/.*: *\([0-9]*\) x *\([0-9]*\),.*/\1x\2/')" = 96x32 ] ||
        fail "compare picture size: $(iinfo pc.png)"
    # $OCIO is the default config, and a JPEG preview.
    expect_exit 0 env OCIO="$CFG" "$EAWDENOISE" in.exr -o o3.exr --preview std.jpg &&
        [ "$(iinfo std.jpg | grep -o 'jpeg')" = jpeg ] && ok "JPEG preview written" ||
        fail "JPEG preview via \$OCIO"
    expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --preview x.png --ocio "$CFG" --view Nope &&
        expect_msg "eawdenoise: x.png: no view 'Nope' for display 'sRGB'; views: Standard, Filmic, Filmic Log, Raw, False Color"
else
    echo "no Blender config or ocioconvert: OCIO part skipped"
fi

# No config: the built-in IEC 61966-2-1 encoding, against the formula.
expect_exit 0 "$EAWDENOISE" in.exr -o b.exr --preview b.png &&
    $PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt, numpy as np
l = np.clip(fmt.read_any('b.exr').astype(np.float64), 0, 1)
fmt.write_oiio('bwant.exr', np.where(l <= 0.0031308, 12.92 * l, 1.055 * l ** (1 / 2.4) - 0.055))" &&
    within b.png bwant.exr && ok "built-in sRGB preview" || fail "built-in sRGB preview"

# In a sequence the preview name is a pattern too; one picture per frame, of that frame.
cp in.exr f_0001.exr && $PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt
fmt.write_oiio('f_0002.exr', fmt.scene(7)[0])"
expect_exit 0 "$EAWDENOISE" 'f_####.exr' -o 'd_####.exr' --preview 'pv_####.png' -q &&
    within pv_0001.png bwant.exr && [ -f pv_0002.png ] && ! cmp -s pv_0001.png pv_0002.png &&
    ok "sequence previews by pattern" || fail "sequence previews"
expect_exit 2 "$EAWDENOISE" 'f_####.exr' -o 'e_####.exr' --preview one.png &&
    expect_msg "eawdenoise: the preview 'one.png' has no frame number, so every frame would overwrite it; use a pattern such as preview_####.png"

# A killed run's temporary preview goes, as outputs' do (tmpfiles.c; pid 999999 is not running).
touch "$(tmpname lp.png 999999 1000000 1)"
expect_exit 0 "$EAWDENOISE" in.exr -o lp.exr --preview lp.png &&
    expect_msg "removed the temporary of a run that was killed" &&
    ! ls -a | grep -q 'lp.png.eawtmp' && ok "stale preview temporary removed"

# Errors: before any work, nothing written.
expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --preview x.tif &&
    expect_msg "eawdenoise: x.tif: a preview is a .png, .jpg or .jpeg picture"
expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --preview-compare &&
    expect_msg "eawdenoise: --preview-compare needs --preview FILE.png; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" in.exr -o x.exr --preview x.png --view Filmic &&
    expect_msg "eawdenoise: x.png: display 'sRGB', view 'Filmic' need an OpenColorIO config"
[ -e x.exr ] && fail "x.exr written by a failed run"

# An output that cannot be written takes its preview back (exit 1 leaves nothing of the frame),
# single file and sequence.
expect_exit 1 "$EAWDENOISE" in.exr -o nodir/x.exr --preview lost.png &&
    expect_msg "eawdenoise: nodir/x.exr: cannot create the output file: No such file or directory"
[ -e lost.png ] && fail "the preview of a failed output was left"
mkdir -p seq && cp in.exr seq/f_0001.exr && cp in.exr seq/f_0002.exr
expect_exit 1 "$EAWDENOISE" 'seq/f_####.exr' -o 'nodir/f_####.exr' --preview 'lost_####.png' -q
[ -e lost_0001.png ] || [ -e lost_0002.png ] && fail "previews of failed outputs were left"
finish
