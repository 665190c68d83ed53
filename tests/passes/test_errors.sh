#!/bin/sh
# tests/passes/test_errors.sh: --passes on inputs that cannot do it, and bad --pass-sigma values:
# exit status (1 input, 2 usage: eawdenoise(1) EXIT STATUS), the one-line message, no output.
. "$ROOT/tests/lib.sh"
LIB=$ROOT/tests/passes/passlib.py
D=$ROOT/tests/data
$PY -c 'import OpenImageIO, numpy' 2>/dev/null || skip "needs python3-openimageio"
all=DiffDir,DiffInd,GlossDir,GlossInd,TransDir,TransInd

# Input errors, exit 1.
$PY "$LIB" synth none.exr drop=$all || fail "synth none"
expect_exit 1 "$EAWDENOISE" none.exr -o o1.exr --passes &&
    expect_msg "eawdenoise: none.exr: --passes: no light passes (DiffDir, DiffInd, GlossDir, GlossInd, TransDir, TransInd, VolumeDir, VolumeInd) in layer 'ViewLayer'; enable them under View Layer > Passes > Light, or drop --passes" &&
    ok "no light passes: exit 1"
[ "$(printf '%s\n' "$OUT" | wc -l)" -eq 1 ] || fail "not one line: $OUT"
[ -e o1.exr ] && fail "output left behind"
$PY "$LIB" synth nocol.exr drop=TransCol || fail "synth nocol"
expect_exit 1 "$EAWDENOISE" nocol.exr -o o2.exr --passes &&
    expect_msg "eawdenoise: nocol.exr: --passes: ViewLayer.TransDir has no TransCol pass to multiply it by; enable TransCol in Blender, or drop --passes" &&
    ok "a pass without its Col: exit 1"
[ -e o2.exr ] && fail "output left behind"
# GlossDir missing while Combined holds its light: recombining would drop it.
$PY "$LIB" synth open.exr drop=GlossDir || fail "synth open"
expect_exit 1 "$EAWDENOISE" open.exr -o o3.exr --passes &&
    expect_msg "--passes: the light passes add up to the colour only within" &&
    expect_msg "(absent: GlossDir, VolumeDir, VolumeInd); enable the missing passes in Blender, or drop --passes" &&
    ok "passes that do not add up: exit 1"
[ -e o3.exr ] && fail "output left behind"
# Blender's volume frame without its VolumeDir/VolumeInd passes: the volume's light is missing.
all_but_volume=$($PY -c 'import OpenImageIO as o,sys; print(",".join(c for c in o.ImageInput.open(sys.argv[1]).spec().channelnames if ".Volume" not in c))' "$D/blender34_volume_4spp.exr")
oiiotool "$D/blender34_volume_4spp.exr" --ch "$all_but_volume" -o novol.exr 2>/dev/null ||
    fail "oiiotool novol"
expect_exit 1 "$EAWDENOISE" novol.exr -o o5.exr --passes &&
    expect_msg "(absent: VolumeDir, VolumeInd); enable the missing passes in Blender" &&
    ok "volume light without volume passes: exit 1"
[ -e o5.exr ] && fail "output left behind"
# A single-layer RGB file has none either.
oiiotool none.exr --ch ViewLayer.Combined.R,ViewLayer.Combined.G,ViewLayer.Combined.B \
    --chnames R,G,B -o plain.exr 2>/dev/null || fail "oiiotool"
expect_exit 1 "$EAWDENOISE" plain.exr -o o4.exr --passes && expect_msg "no light passes" &&
    ok "single-layer file: exit 1"

# In a sequence, such a frame fails (exit 1) and the others are done, with the same result as alone.
cp "$D/blender34_4spp.exr" f_0001.exr && cp none.exr f_0002.exr || fail "copy"
expect_exit 1 "$EAWDENOISE" 'f_####.exr' -o 'o_####.exr' --passes --json &&
    expect_msg "f_0002.exr: --passes: no light passes" && ok "sequence: the frame without passes fails"
[ -e o_0002.exr ] && fail "sequence: output of the failed frame"
expect_exit 0 "$EAWDENOISE" f_0001.exr -o one.exr --passes &&
    $PY "$LIB" compare one.exr o_0001.exr 0 Combined,DiffDir,DiffInd,GlossDir,GlossInd &&
    ok "sequence frame = single frame" || fail "sequence frame differs"

# Usage errors, exit 2.
expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o u.exr --pass-sigma DiffInd=2 &&
    expect_msg "eawdenoise: --pass-sigma needs --passes; see 'eawdenoise --help'" &&
    ok "--pass-sigma alone: exit 2"
expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o u.exr --passes --pass-sigma Diff=2 &&
    expect_msg "--pass-sigma: unknown light pass 'Diff' (known: DiffDir, DiffInd, GlossDir, GlossInd, TransDir, TransInd, VolumeDir, VolumeInd)" &&
    ok "unknown pass: exit 2"
expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o u.exr --passes --pass-sigma DiffInd=-1 &&
    expect_msg "--pass-sigma: DiffInd: '-1' is not a positive number" && ok "negative sigma: exit 2"
expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o u.exr --passes --pass-sigma DiffDir=1,GlossInd &&
    expect_msg "--pass-sigma: 'GlossInd' is not PASS=SIGMA (e.g. DiffInd=2)" && ok "no value: exit 2"
expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o u.exr --passes --pass-sigma DiffInd=nan &&
    expect_msg "is not a positive number" && ok "nan sigma: exit 2"
[ -e u.exr ] && fail "output written on a usage error"
finish
