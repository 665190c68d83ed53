#!/bin/sh
# tests/passes/test_sigma.sh: --pass-sigma gives one light pass its own colour sigma (literal
# σ_c, auto σ_l): a tiny sigma leaves that pass as it was read while the others are filtered,
# and --json reports the sigma each pass used.
. "$ROOT/tests/lib.sh"
LIB=$ROOT/tests/passes/passlib.py
D=$ROOT/tests/data
$PY -c 'import OpenImageIO, numpy' 2>/dev/null || skip "needs python3-openimageio"
IN=$D/blender34_4spp.exr

for m in literal auto; do
    expect_exit 0 "$EAWDENOISE" "$IN" -o t_$m.exr --passes --mode $m --pass-sigma DiffInd=1e-4 \
        --json || continue
    printf '%s\n' "$OUT" | $PY -c '
import json, sys
mode = sys.argv[1]
p = {x["name"]: x for x in json.load(sys.stdin)["passes"]["light"]}
assert abs(p["DiffInd"]["sigma"] - 1e-4) < 1e-9, p["DiffInd"]
assert p["DiffDir"]["sigma"] == (1 if mode == "literal" else 4), p["DiffDir"]
' $m && ok "$m: json sigma per pass" || fail "$m: json $OUT"
    # The tiny-sigma pass is (almost) untouched: a neighbour within 1e-4 is rare in 4-spp noise
    # (measured: literal 8e-7, auto 0.02 relative; with the default sigma both change it by >100x).
    tol=1e-5; [ $m = auto ] && tol=0.05
    $PY "$LIB" compare "$IN" t_$m.exr $tol DiffInd && ok "$m: DiffInd left as read" ||
        fail "$m: DiffInd filtered despite sigma 1e-4"
    # ... while the others are filtered (and DiffInd is, without --pass-sigma).
    $PY "$LIB" compare "$IN" t_$m.exr 0.1 DiffDir >/dev/null && fail "$m: DiffDir not filtered"
    expect_exit 0 "$EAWDENOISE" "$IN" -o d_$m.exr --passes --mode $m || continue
    $PY "$LIB" compare "$IN" d_$m.exr 0.1 DiffInd >/dev/null && fail "$m: DiffInd not filtered"
    $PY "$LIB" compare d_$m.exr t_$m.exr 0 DiffDir,GlossDir,GlossInd &&
        ok "$m: other passes as without --pass-sigma" || fail "$m: other passes changed"
done
# Blender 4.x long names, any case, in a list.
expect_exit 0 "$EAWDENOISE" "$IN" -o l.exr --passes --json \
    --pass-sigma 'diffuse indirect=1e-4,GLOSSDIR=3' || fail "long names"
printf '%s\n' "$OUT" | $PY -c '
import json, sys
p = {x["name"]: x for x in json.load(sys.stdin)["passes"]["light"]}
assert abs(p["DiffInd"]["sigma"] - 1e-4) < 1e-9 and p["GlossDir"]["sigma"] == 3, p
' && ok "long names and lists" || fail "long-name json $OUT"
# A sigma for a pass the file lacks did nothing: a warning says so (not with -q).
expect_exit 0 "$EAWDENOISE" "$IN" -o v.exr --passes --pass-sigma VolumeDir=2,DiffDir=2 &&
    expect_msg "eawdenoise: warning: $IN: --pass-sigma VolumeDir: the file has no VolumeDir pass" &&
    case $OUT in *DiffDir*) fail "warned about DiffDir, which is present: $OUT" ;; *) ok "absent pass's sigma: warning" ;; esac
expect_exit 0 "$EAWDENOISE" "$IN" -o v.exr --passes --pass-sigma VolumeDir=2 -q &&
    { [ -z "$OUT" ] && ok "-q: no warning" || fail "-q printed: $OUT"; }
finish
