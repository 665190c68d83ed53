#!/bin/sh
# test_trace_passes.sh: Blender channel names, attributes, composition law, AOV geometry, background.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "no $EAWTRACE"
CHK="$PY $ROOT/tests/trace/trace_check.py"
for s in box glossy sky atrium shadows; do
    "$EAWTRACE" --scene $s --size 32x24 --spp 4 --seed 9 -q -o $s.exr || fail "$s: render failed"
done
$CHK channels box.exr "$ROOT/tests/trace/data/blender34_passes.exr" || fail "channel list"
# The law below is Blender's own: the genuine Cycles file obeys it to float rounding.
$CHK composition "$ROOT/tests/trace/data/blender34_passes.exr" || fail "Blender's file breaks the composition law"
$CHK attrs box.exr worldToCamera worldToNDC eawtrace:spp eawtrace:seed eawtrace:scene || fail "attributes"
for s in box glossy sky atrium shadows; do
    $CHK composition $s.exr || fail "$s: composition law"
done
$CHK geometry box.exr 1 || fail "box: AOV geometry"
$CHK geometry atrium.exr 0 || fail "atrium: AOV geometry"
$CHK geometry glossy.exr 0 || fail "glossy: AOV geometry"
$CHK background sky.exr || fail "sky: background semantics"
# The standard tools read the files.
need iinfo
iinfo -v box.exr >info.txt 2>&1 || fail "iinfo cannot read the file"
grep -q "43 channel" info.txt && grep -q "ViewLayer.Denoising Albedo.R" info.txt &&
    grep -q "worldToNDC" info.txt && ok "iinfo lists 43 channels and the matrices" || fail "iinfo: $(head -5 info.txt)"
oiiotool --stats box.exr >stats.txt 2>&1 && grep -q "Stats Avg" stats.txt && ok "oiiotool --stats reads it" ||
    fail "oiiotool: $(head -3 stats.txt)"
oiiotool box.exr --ch "R=ViewLayer.Combined.R,G=ViewLayer.Combined.G,B=ViewLayer.Combined.B" -o c.tif \
    >conv.txt 2>&1 && [ -s c.tif ] && ok "oiiotool extracts Combined" || fail "oiiotool --ch: $(cat conv.txt)"
finish
