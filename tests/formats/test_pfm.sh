# test_pfm.sh: PFM inputs (hand-made bytes per the spec) give the same denoised pixels as the same
# values in EXR (and float TIFF); orientation, byte order, grey; PFM output read back by hand.
. "$ROOT/tests/lib.sh"
F="$PY $ROOT/tests/formats/fmt.py"
$F make s || { echo "cannot make inputs"; exit 1; }

# A tiny colour sigma makes the filter the identity (to rounding): what the reader decoded.
expect_exit 0 "$EAWDENOISE" s_c.pfm --mode literal --sigma-color 1e-20 -o id_le.exr &&
    $F is id_le.exr c >/dev/null && ok "little-endian PFM read top row first" ||
    fail "little-endian PFM decoded wrongly"
expect_exit 0 "$EAWDENOISE" s_c_be.pfm --mode literal --sigma-color 1e-20 -o id_be.exr &&
    $F is id_be.exr c >/dev/null && ok "big-endian PFM (scale +1.0)" || fail "big-endian PFM"
expect_exit 0 "$EAWDENOISE" s_grey.pfm --mode literal --sigma-color 1e-20 -o id_grey.pfm &&
    $F is id_grey.pfm grey >/dev/null && ok "grey Pf copied to R, G, B" || fail "grey PFM"
# Our writer, parsed by an independent reader: header bytes, size, rows bottom up.
[ "$($F pfmheader id_grey.pfm)" = "b'PF' b'48 32' b'-1.0'" ] && ok "PFM header PF / 48 32 / -1.0" ||
    fail "PFM header: $($F pfmheader id_grey.pfm)"
expect_exit 0 "$EAWDENOISE" s_c.exr --mode literal --sigma-color 1e-20 -o id_w.pfm &&
    $F is id_w.pfm c >/dev/null && ok "PFM written bottom row first, little-endian" ||
    fail "PFM writer layout"

# The round trip the issue asks for: PFM inputs and EXR inputs, same options, same pixels.
for o in "" "--mode literal --levels 3 --sigma-color 0.5" "--mode literal --sigma-normal 0.3 --sigma-color 2"; do
    expect_exit 0 "$EAWDENOISE" s_c.pfm --albedo-file s_a.pfm --normal-file s_n.pfm $o -o p.pfm &&
    expect_exit 0 "$EAWDENOISE" s_c.exr --albedo-file s_a.exr --normal-file s_n.exr $o -o e.exr &&
    expect_exit 0 "$EAWDENOISE" s_c.tif --albedo-file s_a.tif --normal-file s_n.tif $o -o t.tif &&
    $F same p.pfm e.exr 0 >/dev/null && $F same t.tif e.exr 0 >/dev/null &&
    ok "PFM, EXR and TIFF inputs denoise identically ($o)" || fail "formats differ ($o)"
done
# ... and the normal file is really used (otherwise the check above proves little).
expect_exit 0 "$EAWDENOISE" s_c.pfm -o nonormal.pfm
$F differ nonormal.pfm p.pfm 0.01 >/dev/null && ok "the PFM normal changes the result" ||
    fail "the PFM normal file made no difference"
# EXR still goes through OpenEXRCore: a PFM output of an EXR input equals the EXR output.
expect_exit 0 "$EAWDENOISE" s_c.exr --normal-file s_n.exr -o e2.pfm &&
    expect_exit 0 "$EAWDENOISE" s_c.exr --normal-file s_n.exr -o e2.exr &&
    $F same e2.pfm e2.exr 0 >/dev/null && ok "EXR in, PFM out = EXR out" || fail "PFM output differs"
# HDR (RGBE) inputs: the same as an EXR holding what the RGBE file decodes to.
expect_exit 0 "$EAWDENOISE" s_c.exr --mode literal --sigma-color 1e-20 -o q.hdr &&
    $PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt
a, _ = fmt.read_oiio('q.hdr'); fmt.write_oiio('q.exr', a)" &&
    expect_exit 0 "$EAWDENOISE" q.hdr --normal-file s_n.pfm -o qh.exr &&
    expect_exit 0 "$EAWDENOISE" q.exr --normal-file s_n.pfm -o qe.exr &&
    $F same qh.exr qe.exr 0 >/dev/null && ok "HDR input = EXR of its decoded values" || fail "HDR input"
finish
