# test_colorspace.sh: --colorspace filters in scene-linear and writes back in the input's space,
# checked against ocioconvert (opencolorio-tools) and the IEC 61966-2-1 formula; colour facts
# (oiio:ColorSpace, chromaticities) survive to the output.
. "$ROOT/tests/lib.sh"
F="$PY $ROOT/tests/formats/fmt.py"
CFG=/usr/share/blender/datafiles/colormanagement/config.ocio
unset OCIO
$PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt, numpy as np
c = fmt.scene()[0]
e = np.clip(c / 3, 0, 1)
e = np.where(e <= 0.0031308, 12.92 * e, 1.055 * e ** (1 / 2.4) - 0.055).astype('float32')
fmt.write_oiio('enc.tif', e)
fmt.write_oiio('enc.png', e, 'uint16', [('oiio:ColorSpace', None, 'sRGB')])
fmt.write_oiio('chroma.exr', c, 'float',
               [('chromaticities', 'float[8]', (0.7, 0.3, 0.1, 0.8, 0.1, 0.05, 0.3, 0.3))])
" || { echo "cannot make inputs"; exit 1; }

# Through Blender's config, against ocioconvert doing the same conversions around a linear run.
if [ -f "$CFG" ] && command -v ocioconvert >/dev/null; then
    OCIO=$CFG ocioconvert enc.tif sRGB lin.exr Linear >/dev/null &&
        expect_exit 0 "$EAWDENOISE" lin.exr -o lin_out.exr &&
        OCIO=$CFG ocioconvert lin_out.exr Linear want.tif sRGB >/dev/null &&
        expect_exit 0 "$EAWDENOISE" enc.tif --colorspace sRGB --ocio "$CFG" -o got.tif &&
        $F same got.tif want.tif 1e-6 >/dev/null &&
        ok "--colorspace sRGB (Blender config) = ocioconvert, linear denoise, ocioconvert" ||
        fail "--colorspace through OCIO differs from ocioconvert"
    $F differ got.tif enc.tif 0.01 >/dev/null || fail "nothing was filtered"
    # Blender's sRGB is a 1D LUT (srgb.spi1d): the round trip is exact to its resolution.
    expect_exit 0 "$EAWDENOISE" enc.tif --colorspace sRGB --ocio "$CFG" --mode literal --sigma-color 1e-20 -o rt.tif &&
        $F same rt.tif enc.tif 2e-4 >/dev/null && ok "OCIO round trip" || fail "OCIO round trip"
    expect_exit 0 env OCIO="$CFG" "$EAWDENOISE" enc.tif --colorspace sRGB -o env.tif &&
        $F same env.tif got.tif 0 >/dev/null && ok "\$OCIO is the default config" || fail "\$OCIO not used"
    expect_exit 2 "$EAWDENOISE" enc.tif --colorspace Nope --ocio "$CFG" -o x.tif &&
        expect_msg "eawdenoise: enc.tif: no colour space 'Nope' in $CFG; colour spaces: Linear, Raw," &&
        expect_msg "Filmic sRGB"
else
    echo "no Blender config or ocioconvert: OCIO part skipped"
fi

# Built-in sRGB, no config: the IEC 61966-2-1 formula around a linear run. Literal mode: its
# weights are smooth in the input, so float32 rounding of the linearised input (ours against
# numpy's) stays below 2e-6 here; auto mode's variance-scaled weights amplify it to about 2.2e-6.
$PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt, numpy as np
e = fmt.read_any('enc.tif').astype(np.float64)
l = np.where(e <= 0.04045, e / 12.92, ((e + 0.055) / 1.055) ** 2.4)
fmt.write_oiio('blin.exr', l.astype(np.float32))" &&
    expect_exit 0 "$EAWDENOISE" --mode literal blin.exr -o blin_out.exr &&
    $PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt, numpy as np
l = fmt.read_any('blin_out.exr').astype(np.float64)
e = np.where(l <= 0.0031308, 12.92 * l, 1.055 * np.abs(l) ** (1 / 2.4) - 0.055)
fmt.write_oiio('bwant.tif', e.astype(np.float32))" &&
    expect_exit 0 "$EAWDENOISE" --mode literal enc.tif --colorspace sRGB -o bgot.tif &&
    $F same bgot.tif bwant.tif 2e-6 >/dev/null && ok "built-in sRGB = the IEC formula" ||
    fail "built-in sRGB"
expect_exit 0 "$EAWDENOISE" enc.tif --colorspace sRGB --mode literal --sigma-color 1e-20 -o brt.tif &&
    $F same brt.tif enc.tif 1e-6 >/dev/null && ok "built-in round trip" || fail "built-in round trip"
expect_exit 2 "$EAWDENOISE" enc.tif --colorspace ACEScg -o x.tif &&
    expect_msg "eawdenoise: enc.tif: colour space 'ACEScg' needs an OpenColorIO config; give --ocio CONFIG or set \$OCIO (without one only the built-in sRGB and linear exist)"
[ -e x.tif ] && fail "x.tif written by a failed run"
# Blender's LUT and the formula differ a little: so the $OCIO check above saw the config.
[ ! -e got.tif ] || $F differ got.tif bgot.tif 0 >/dev/null ||
    fail "the OCIO and built-in results are the same: the \$OCIO check proves nothing"

# Colour facts survive: PNG's oiio:ColorSpace to PNG and to EXR; EXR chromaticities to EXR.
expect_exit 0 "$EAWDENOISE" enc.png --colorspace sRGB -o o.png &&
    expect_exit 0 "$EAWDENOISE" enc.png --colorspace sRGB -o o.exr &&
    expect_exit 0 "$EAWDENOISE" chroma.exr -o c.exr
iinfo -v o.png | grep -q 'oiio:ColorSpace: "sRGB"' && ok "PNG keeps oiio:ColorSpace" ||
    fail "PNG output lost its colour space"
exrheader o.exr | grep -q 'oiio:ColorSpace (type string): "sRGB"' &&
    ok "EXR from PNG carries oiio:ColorSpace" || fail "EXR output lacks oiio:ColorSpace"
exrheader c.exr | grep -A4 '^chromaticities' | tr -s ' ' | grep -q 'blue (0.1 0.05)' &&
    ok "EXR keeps chromaticities" || fail "chromaticities lost"
# An EXR from a TIFF with chromaticities metadata: through eaw_image_write's attribute.
$PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt
fmt.write_oiio('lin16.png', fmt.read_any('enc.tif'), 'uint16', [('oiio:ColorSpace', None, 'ACEScg')])"
expect_exit 0 "$EAWDENOISE" lin16.png -o l.exr &&
    exrheader l.exr | grep -q 'oiio:ColorSpace (type string): "ACEScg"' &&
    ok "a non-sRGB tag survives too" || fail "ACEScg tag lost"
finish
