#!/bin/sh
# test_idiff.sh: eawdiff's RMSE and max error agree with OpenImageIO's idiff and compare().
. "$ROOT/tests/lib.sh"
need idiff
need oiiotool
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1

# Blender's multilayer fixtures: idiff compares every channel of a file, so hand it the colour
# only; eawdiff reads the multilayer files and finds Combined itself.
D=$ROOT/tests/data
CH=ViewLayer.Combined.R,ViewLayer.Combined.G,ViewLayer.Combined.B
for f in blender34_ref blender34_4spp blender34_4spp_half; do
    oiiotool "$D/$f.exr" --ch $CH --chnames R,G,B -o "$f.rgb.exr" || fail "oiiotool $f"
done

# pair: what eawdiff reads (ref test) and what idiff reads (ref test)
check_pair() {
    "$EAWDIFF" --json --no-ssim --no-flip "$1" "$2" >out.json
    rc=$?
    [ $rc -eq 0 ] || { fail "eawdiff $1 $2 exit $rc"; return; }
    idiff "$3" "$4" >idiff.txt 2>&1
    if $PY - "$3" "$4" <<'PYEOF'; then ok "$1 vs $2 agrees with idiff"; else fail "$1 vs $2"; fi
import json, re, sys
import OpenImageIO as oiio
ours = json.load(open("out.json"))["tests"][0]
a, b = oiio.ImageBuf(sys.argv[1]), oiio.ImageBuf(sys.argv[2])
cr = oiio.ImageBufAlgo.compare(a, b, 1e-6, 1e-6)
names = a.spec().channelnames
bad = 0
def rel(x, y):
    return abs(x - y) / max(abs(y), 1e-30)
# compare(): full double precision, the 1e-6 relative gate
for what, x, y in (("RMS", ours["rmse"], cr.rms_error), ("max", ours["max"]["value"], cr.maxerror)):
    print("%s: eawdiff %.10g  OIIO compare %.10g  rel %.2e" % (what, x, y, rel(x, y)))
    if rel(x, y) > 1e-6:
        bad = 1
loc = (ours["max"]["x"], ours["max"]["y"], ours["max"]["channel"].split(".")[-1])
if loc != (cr.maxx, cr.maxy, names[cr.maxc].split(".")[-1]):
    print("max location differs:", loc, (cr.maxx, cr.maxy, names[cr.maxc]))
    bad = 1
# idiff's own printout (6 significant digits)
txt = open("idiff.txt").read()
rms = float(re.search(r"RMS error = (\S+)", txt).group(1))
m = re.search(r"Max error\s+= (\S+) @ \((\d+), (\d+), (\w+)\)", txt)
print("idiff: RMS %s, max %s @ (%s, %s, %s)" % (rms, m.group(1), m.group(2), m.group(3), m.group(4)))
if rel(ours["rmse"], rms) > 5e-6 or rel(ours["max"]["value"], float(m.group(1))) > 5e-6:
    bad = 1
if (loc[0], loc[1]) != (int(m.group(2)), int(m.group(3))) or loc[2] != m.group(4).split(".")[-1]:
    print("idiff max location differs")
    bad = 1
sys.exit(bad)
PYEOF
}

check_pair ref.exr noisy.exr ref.exr noisy.exr
check_pair ref.exr half.exr ref.exr half.exr
check_pair ref.exr offset.exr ref.exr offset.exr
check_pair noisy.exr ref.exr noisy.exr ref.exr
check_pair layers.exr layers_test.exr ref.exr noisy.exr
check_pair "$D/blender34_ref.exr" "$D/blender34_4spp.exr" blender34_ref.rgb.exr blender34_4spp.rgb.exr
check_pair "$D/blender34_ref.exr" "$D/blender34_4spp_half.exr" blender34_ref.rgb.exr blender34_4spp_half.rgb.exr
# A pass other than colour: Blender's DiffDir against its counterpart.
CH=ViewLayer.DiffDir.R,ViewLayer.DiffDir.G,ViewLayer.DiffDir.B
oiiotool "$D/blender34_ref.exr" --ch $CH --chnames R,G,B -o dref.exr
oiiotool "$D/blender34_4spp.exr" --ch $CH --chnames R,G,B -o dtest.exr
"$EAWDIFF" --channels DiffDir --json --no-ssim --no-flip "$D/blender34_ref.exr" "$D/blender34_4spp.exr" >out.json
$PY - <<'PYEOF' || fail "DiffDir vs idiff"
import json, sys
import OpenImageIO as oiio
o = json.load(open("out.json"))["tests"][0]
cr = oiio.ImageBufAlgo.compare(oiio.ImageBuf("dref.exr"), oiio.ImageBuf("dtest.exr"), 1e-6, 1e-6)
print(o["channels"], o["rmse"], cr.rms_error)
assert o["channels"] == ["ViewLayer.DiffDir." + c for c in "RGB"]
assert abs(o["rmse"] - cr.rms_error) <= 1e-6 * cr.rms_error
assert abs(o["max"]["value"] - cr.maxerror) <= 1e-6 * cr.maxerror
PYEOF
# Tracer inputs against their references: rendered here small, and `make testdata`'s when present.
if [ -x "$EAWTRACE" ]; then
    "$EAWTRACE" -q --scene box --size 64x48 --spp 2 --seed 2 -o tr2.exr &&
        "$EAWTRACE" -q --scene box --size 64x48 --spp 64 --seed 64 -o tr64.exr || fail "eawtrace"
    CH=ViewLayer.Combined.R,ViewLayer.Combined.G,ViewLayer.Combined.B
    for f in tr2 tr64; do oiiotool $f.exr --ch $CH --chnames R,G,B -o $f.rgb.exr; done
    check_pair tr64.exr tr2.exr tr64.rgb.exr tr2.rgb.exr
else
    echo "no $EAWTRACE: tracer pair not rendered"
fi
for s in box atrium; do
    r=$ROOT/testdata/${s}_ref.exr t=$ROOT/testdata/${s}_4spp.exr
    [ -f "$r" ] && [ -f "$t" ] || continue
    oiiotool "$r" --ch $CH --chnames R,G,B -o r.rgb.exr && oiiotool "$t" --ch $CH --chnames R,G,B -o t.rgb.exr
    check_pair "$r" "$t" r.rgb.exr t.rgb.exr
done
finish
