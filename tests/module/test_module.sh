# test_module.sh: OpenImageIO/OpenColorIO live in eaw-oiio.so, loaded only when a run needs them:
# an EXR run maps neither library; PNG, TIFF, --preview, --colorspace and eawdiff's pictures load
# the module from beside the program or BINDIR/../lib/eaw; a missing or stale module is a
# one-line error with exit status 1 (eawdiff: 2) only for a run that needs it.
. "$ROOT/tests/lib.sh"
IN=$ROOT/tests/data/blender34_4spp.exr
MOD=$BUILD/eaw-oiio.so
[ -f "$MOD" ] || { fail "no $MOD"; finish; }

# ld.so names every object it loads (dlopen included) on LD_DEBUG=files.
loaded() { # file-of-ld-debug-output: the libraries loaded, one a line
    sed -n 's/.*file=\([^ ]*\) \[0\]; *\(needed\|dynamically loaded\) by.*/\1/p' "$1" | sort -u
}

for lib in OpenImageIO OpenColorIO; do
    ldd "$EAWDENOISE" | grep -q "lib$lib" && fail "eawdenoise links lib$lib"
    ldd "$EAWDIFF" | grep -q "lib$lib" && fail "eawdiff links lib$lib"
done
LD_DEBUG=files LD_DEBUG_OUTPUT=$TEST_TMP/exr "$EAWDENOISE" "$IN" -o out.exr --mode literal -q ||
    fail "EXR run"
cat "$TEST_TMP"/exr.* >exr.log
loaded exr.log >exr.libs
[ -s exr.libs ] || fail "LD_DEBUG named no library (cannot check what an EXR run loads)"
grep -E 'OpenImageIO|OpenColorIO|eaw-oiio' exr.libs && fail "an EXR run loaded the libraries above"
n=$(wc -l <exr.libs)
[ "$n" -le 20 ] && ok "EXR run: $n shared objects, no OpenImageIO/OpenColorIO" ||
    fail "an EXR run loads $n shared objects"

LD_DEBUG=files LD_DEBUG_OUTPUT=$TEST_TMP/png "$EAWDENOISE" "$IN" -o out.png --mode literal -q ||
    fail "PNG run"
cat "$TEST_TMP"/png.* >png.log
loaded png.log >png.libs
grep -q "^$MOD$" png.libs && grep -q libOpenImageIO png.libs &&
    ok "a PNG output loads $MOD and OpenImageIO" || fail "PNG run did not load $MOD: $(cat png.libs)"
# The PNG has the EXR's pixels: OpenImageIO reads both (independent of our reader).
$PY -c "
import OpenImageIO as oiio, numpy as np, sys
e = oiio.ImageBuf('out.exr').get_pixels(oiio.FLOAT)
p = oiio.ImageBuf('out.png').get_pixels(oiio.FLOAT)
names = oiio.ImageBuf('out.exr').spec().channelnames
rgb = np.stack([e[..., names.index('ViewLayer.Combined.' + c)] for c in 'RGB'], -1)
d = np.abs(np.clip(rgb, 0, 1) - p[..., :3]).max()
sys.exit(0 if d <= 0.5 / 65535 + 1e-6 else 1)" && ok "PNG through the module = the EXR output" ||
    fail "PNG pixels differ from the EXR output"

# Alone in a directory (no module beside it nor in ../lib/eaw): EXR works, the rest fails.
mkdir -p lone/bin
cp "$EAWDENOISE" "$EAWDIFF" lone/bin/
L=$TEST_TMP/lone/bin
expect_exit 0 "$L/eawdenoise" "$IN" -o lone.exr --mode literal -q && ok "EXR without the module"
# The install directory the build configured (PREFIX/lib/eaw): a module there would be found.
installed=$(strings -a "$EAWDENOISE" | grep -m1 '^/.*/eaw-oiio\.so$')
[ -n "$installed" ] && [ ! -f "$installed" ] && installed=
if [ -z "$installed" ]; then
    expect_exit 1 "$L/eawdenoise" "$IN" -o lone.png -q &&
        expect_msg "eawdenoise: lone.png: writing PNG files needs the OpenImageIO/OpenColorIO module eaw-oiio.so, which is not installed (looked in $L, $L/../lib/eaw and " &&
        expect_msg "); run make install, or set EAW_OIIO_MODULE to its path" &&
        ok "missing module: writing PNG"
    [ "$(printf '%s\n' "$OUT" | wc -l)" -eq 1 ] || fail "not one line: $OUT"
    [ -e lone.png ] && fail "lone.png written"
    ls -a | grep -q eawtmp && fail "temporary file left"
    expect_exit 1 "$L/eawdenoise" "$IN" -o lone2.exr --preview p.png -q &&
        expect_msg "eawdenoise: p.png: a display transform (previews, display metrics, pictures) needs the OpenImageIO/OpenColorIO module eaw-oiio.so, which is not installed" &&
        ok "missing module: --preview"
    [ -e lone2.exr ] && fail "lone2.exr written by a failed --preview run"
    expect_exit 2 "$L/eawdiff" "$IN" out.exr --montage m.png &&
        expect_msg "needs the OpenImageIO/OpenColorIO module eaw-oiio.so, which is not installed" &&
        ok "missing module: eawdiff --montage"
    expect_exit 0 "$L/eawdiff" "$IN" out.exr && ok "eawdiff without the module"
else
    echo "note: a module is installed in $installed: the 'not installed' checks are left out"
fi
# A path that does not load.
expect_exit 1 env EAW_OIIO_MODULE="$TEST_TMP/none.so" "$EAWDENOISE" "$IN" -o cs.exr --colorspace sRGB -q &&
    expect_msg "eawdenoise: $IN: --colorspace needs the OpenImageIO/OpenColorIO module eaw-oiio.so, but $TEST_TMP/none.so does not load (" &&
    ok "EAW_OIIO_MODULE that does not load"
# eawdiff's pictures likewise: the module's message, without a hint about the directory.
expect_exit 2 env EAW_OIIO_MODULE="$TEST_TMP/none.so" "$EAWDIFF" --diff-image err.png "$IN" "$IN" &&
    expect_msg "eawdiff: err.png: error pictures needs the OpenImageIO/OpenColorIO module eaw-oiio.so, but $TEST_TMP/none.so does not load (" &&
    case $OUT in *writable*) fail "eawdiff hints at the directory for a module that does not load: $OUT" ;; *) ok "eawdiff: module that does not load" ;; esac
# A module of another version.
printf 'const char eaw_oiio_module_version[] = "0.0.0-other";\n' >old.c
${CC:-cc} -shared -fPIC -o old.so old.c || fail "cannot build old.so"
expect_exit 1 env EAW_OIIO_MODULE="$TEST_TMP/old.so" "$EAWDENOISE" "$IN" -o old.tif -q &&
    expect_msg "eawdenoise: old.tif: writing TIFF files needs the OpenImageIO/OpenColorIO module eaw-oiio.so, but $TEST_TMP/old.so is of version 0.0.0-other, not " &&
    ok "module of another version refused"

# An install layout: BINDIR/../lib/eaw/eaw-oiio.so.
mkdir -p inst/bin inst/lib/eaw
cp "$EAWDENOISE" inst/bin/ && cp "$MOD" inst/lib/eaw/
expect_exit 0 "$TEST_TMP/inst/bin/eawdenoise" "$IN" -o inst.png --mode literal -q &&
    cmp -s inst.png out.png && ok "module found in BINDIR/../lib/eaw" || fail "install layout: inst.png"
finish
