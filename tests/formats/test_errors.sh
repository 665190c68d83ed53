# test_errors.sh: format errors: exact exit status and message, nothing written.
. "$ROOT/tests/lib.sh"
F="$PY $ROOT/tests/formats/fmt.py"
$F make s || { echo "cannot make inputs"; exit 1; }
head -c 100 s_c.pfm > trunc.pfm
printf 'PF\n48 x\n-1.0\n' > badsize.pfm
printf 'PF\n4 4\n0\n' > badscale.pfm
printf 'PX\n4 4\n-1.0\n' > notpfm.pfm
printf 'PF\n4 4\nnan\n' > nanscale.pfm
printf 'PF\n4 4\n-inf\n' > infscale.pfm
printf 'PF\n4 4\n\001\002\003\004\005\006\007\010\016\017\020\021\022ABCDEFGHIJKL\n' > noscale.pfm
printf 'some bytes' > img.xyz

nothing() { # no output file and no temporary left
    [ -e "$1" ] && fail "$1 was written"
    ls -a | grep -q eawtmp && fail "a temporary was left"
    return 0
}
expect_exit 1 "$EAWDENOISE" trunc.pfm -o o.exr &&
    expect_msg "eawdenoise: trunc.pfm: the PFM is truncated: fewer pixels than its header says"
nothing o.exr
expect_exit 1 "$EAWDENOISE" badsize.pfm -o o.exr &&
    expect_msg "eawdenoise: badsize.pfm: PFM header: bad width or height"
expect_exit 1 "$EAWDENOISE" badscale.pfm -o o.exr &&
    expect_msg "eawdenoise: badscale.pfm: PFM header: the scale '0' is not a finite non-zero number"
expect_exit 1 "$EAWDENOISE" nanscale.pfm -o o.exr &&
    expect_msg "eawdenoise: nanscale.pfm: PFM header: the scale 'nan' is not a finite non-zero number"
expect_exit 1 "$EAWDENOISE" infscale.pfm -o o.exr &&
    expect_msg "eawdenoise: infscale.pfm: PFM header: the scale '-inf' is not a finite non-zero number"
# No scale line: the raster's bytes are not echoed (only printable ones, at most 20).
expect_exit 1 "$EAWDENOISE" noscale.pfm -o o.exr &&
    expect_msg "eawdenoise: noscale.pfm: PFM header: the scale '?????????????ABCDEFG...' is not a finite non-zero number"
nothing o.exr
expect_exit 1 "$EAWDENOISE" notpfm.pfm -o o.exr &&
    expect_msg "eawdenoise: notpfm.pfm: not a PFM file (it does not start with PF or Pf)"
expect_exit 1 "$EAWDENOISE" s_c.pfm --normal-file trunc.pfm -o o.exr &&
    expect_msg "eawdenoise: trunc.pfm: the PFM is truncated"
expect_exit 1 "$EAWDENOISE" nosuch.pfm -o o.exr &&
    expect_msg "eawdenoise: nosuch.pfm: cannot open: No such file or directory"
nothing o.exr
expect_exit 1 "$EAWDENOISE" img.xyz -o o.exr &&
    expect_msg "eawdenoise: img.xyz: unknown image format '.xyz': not EXR or PFM, and eawdenoise reads only .exr, .pfm, .hdr, .tif, .tiff and .png files"
# An EXR with another name still takes the EXR path (its magic number).
cp s_c.exr renamed.xyz
expect_exit 0 "$EAWDENOISE" renamed.xyz -o r.pfm && ok "EXR recognised by content"
expect_exit 2 "$EAWDENOISE" s_c.pfm -o o.xyz &&
    expect_msg "eawdenoise: 'o.xyz': unknown output format; name it .exr, .pfm, .hdr, .tif, .tiff or .png; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" s_c.pfm -o noextension &&
    expect_msg "eawdenoise: 'noextension': unknown output format"
nothing o.xyz
# A sequence's output pattern is checked the same way, before any frame runs.
cp s_c.pfm f_0001.pfm && cp s_c.pfm f_0002.pfm
expect_exit 2 "$EAWDENOISE" f_####.pfm -o 'o_####.xyz' &&
    expect_msg "eawdenoise: 'o_####.xyz': unknown output format; name it .exr, .pfm, .hdr, .tif, .tiff or .png; see 'eawdenoise --help'"
ls o_* >/dev/null 2>&1 && fail "a frame of o_####.xyz was written"
expect_exit 0 "$EAWDENOISE" f_####.pfm -o 'o_####.pfm' && [ -s o_0001.pfm ] && [ -s o_0002.pfm ] &&
    ok "a sequence with a known output format runs"
# PFM memory limit: 48*32*3 floats = 18432 bytes.
expect_exit 1 "$EAWDENOISE" s_c.pfm --max-memory 1K -o o.exr &&
    expect_msg "eawdenoise: s_c.pfm: the image needs more memory than --max-memory allows"
expect_exit 1 "$EAWDENOISE" s_c.tif --max-memory 1K -o o.exr &&
    expect_msg "eawdenoise: s_c.tif: the image needs more memory than --max-memory allows"
# A directory where the PFM output should go.
mkdir d.pfm
expect_exit 1 "$EAWDENOISE" s_c.pfm -o d.pfm && expect_msg "eawdenoise: d.pfm: is not a regular file (a directory); outputs are replaced by rename"
finish
