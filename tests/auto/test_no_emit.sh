#!/bin/sh
# tests/auto/test_no_emit.sh: a variance AOV without an Emit pass (a renderer that writes the
# one and not the other; or Env kept, 0 here, and Emit dropped): the lamp's edge, whose sample variance is 1000x the ceiling's, must not
# blend with the ceiling (EAW_AUTO_AOV_VAR_CAP, auto.h). Against a 256-spp reference the box at
# 4 spp with Emit dropped stays within 1.5x of its error with Emit (it was 9x: 0.063 against
# 0.0073 at 128x128) and below literal mode's.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "needs eawtrace"
"$EAWTRACE" -q --scene box --size 128x128 --spp 4 --seed 1 -o in.exr || fail "trace input"
"$EAWTRACE" -q --scene box --size 128x128 --spp 256 --seed 2 -o ref.exr || fail "trace reference"
$PY - in.exr noemit.exr Emit,Env <<'PY' && $PY - in.exr envonly.exr Emit <<'PY2' || fail "make the files without Emit"
import OpenImageIO as oiio, numpy as np, sys
i = oiio.ImageInput.open(sys.argv[1]); s = i.spec()
a = i.read_image(0, 0, 0, s.nchannels, oiio.FLOAT); i.close()
n = list(s.channelnames)
keep = [k for k, c in enumerate(n) if c.split(".")[1] not in sys.argv[3].split(",")]
assert len(keep) < len(n), "no Emit pass to drop"
s2 = oiio.ImageSpec(s.width, s.height, len(keep), oiio.FLOAT)
s2.channelnames = [n[k] for k in keep]
o = oiio.ImageOutput.create(sys.argv[2]); o.open(sys.argv[2], s2)
o.write_image(np.ascontiguousarray(a[..., keep])); o.close()
PY
import OpenImageIO as oiio, numpy as np, sys
i = oiio.ImageInput.open(sys.argv[1]); s = i.spec()
a = i.read_image(0, 0, 0, s.nchannels, oiio.FLOAT); i.close()
n = list(s.channelnames)
keep = [k for k, c in enumerate(n) if c.split(".")[1] not in sys.argv[3].split(",")]
s2 = oiio.ImageSpec(s.width, s.height, len(keep), oiio.FLOAT)
s2.channelnames = [n[k] for k in keep]
o = oiio.ImageOutput.create(sys.argv[2]); o.open(sys.argv[2], s2)
o.write_image(np.ascontiguousarray(a[..., keep])); o.close()
PY2
relmse() { # test.exr: relMSE of its colour against ref.exr
    "$EAWDIFF" --json ref.exr "$1" | $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])'
}
"$EAWDENOISE" -q in.exr -o with.exr && "$EAWDENOISE" -q noemit.exr -o without.exr &&
    "$EAWDENOISE" -q envonly.exr -o envonly_out.exr &&
    "$EAWDENOISE" -q --mode literal noemit.exr -o literal.exr || fail "denoise"
e_with=$(relmse with.exr) && e_without=$(relmse without.exr) && e_lit=$(relmse literal.exr) ||
    fail "eawdiff"
echo "relMSE with Emit $e_with, without $e_without, literal without $e_lit"
$PY -c "import sys; a, b, l = $e_with, $e_without, $e_lit; sys.exit(not (b <= 1.5 * a and b < l))" &&
    ok "without Emit within 1.5x of with Emit, below literal" ||
    fail "without Emit: $e_without against $e_with with Emit and $e_lit literal"
# Env kept (0 in this closed box) but Emit dropped: the same as no emission pass at all.
e_env=$(relmse envonly_out.exr) || fail "eawdiff"
[ "$e_env" = "$e_without" ] && ok "Env of zeros alone: as without emission ($e_env)" ||
    fail "Env of zeros alone: $e_env against $e_without"
finish
