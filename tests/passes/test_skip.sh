#!/bin/sh
# tests/passes/test_skip.sh: an all-zero light pass is not filtered, is reported as skipped in
# --json and -v, and the output equals the path that filters it (--no-skip).
. "$ROOT/tests/lib.sh"
LIB=$ROOT/tests/passes/passlib.py
D=$ROOT/tests/data
$PY -c 'import OpenImageIO, numpy' 2>/dev/null || skip "needs python3-openimageio"

# The noisy Blender frame with GlossInd zeroed (Combined adjusted so that it still closes).
$PY "$LIB" zero "$D/blender34_4spp.exr" z.exr GlossInd || fail "zero GlossInd"
for m in literal auto; do
    expect_exit 0 "$EAWDENOISE" z.exr -o s_$m.exr --passes --mode $m --json || continue
    printf '%s\n' "$OUT" | $PY -c '
import json, sys
p = {x["name"]: x for x in json.load(sys.stdin)["passes"]["light"]}
assert p["GlossInd"]["status"] == "skipped-empty", p["GlossInd"]
assert p["GlossInd"]["seconds"] == 0, p["GlossInd"]
for k in ("DiffDir", "DiffInd", "GlossDir"):
    assert p[k]["status"] == "filtered" and p[k]["seconds"] > 0, p[k]
for k in ("TransDir", "TransInd"):
    assert p[k]["status"] == "absent" and p[k]["pass"] is None, p[k]
' && ok "$m: json reports GlossInd skipped-empty" || fail "$m: json $OUT"
    expect_exit 0 "$EAWDENOISE" z.exr -o n_$m.exr --passes --mode $m --no-skip --json || continue
    printf '%s\n' "$OUT" | $PY -c '
import json, sys
p = {x["name"]: x for x in json.load(sys.stdin)["passes"]["light"]}
assert p["GlossInd"]["status"] == "filtered", p["GlossInd"]
' && ok "$m: --no-skip filters it" || fail "$m: --no-skip json"
done
# Literal mode ignores --no-skip otherwise, so the two runs must agree bit for bit: filtering
# zeros gives zeros exactly (sum of h*w*0 over sum of h*w).
$PY "$LIB" compare s_literal.exr n_literal.exr 0 Combined,DiffDir,DiffInd,GlossDir,GlossInd &&
    ok "literal: skipping = not skipping, bit-exact" || fail "literal: skip differs"
# Auto mode's --no-skip also switches off its tile and term skips (tests/auto): the skipped pass
# is exactly 0 both ways and Combined agrees within those skips' tolerance.
$PY "$LIB" compare z.exr s_auto.exr 0 GlossInd && $PY "$LIB" compare z.exr n_auto.exr 0 GlossInd &&
    ok "auto: the empty pass stays 0" || fail "auto: empty pass"
$PY "$LIB" compare s_auto.exr n_auto.exr 1e-4 Combined,DiffDir,DiffInd,GlossDir &&
    ok "auto: skipping = not skipping within 1e-4" || fail "auto: skip differs"
expect_exit 0 "$EAWDENOISE" z.exr -o v.exr --passes -v && expect_msg "GlossInd  skipped-empty" &&
    ok "-v reports the skip"
finish
