#!/bin/sh
# test_trace_cli.sh: eawtrace's command line: help, version, scene list, usage errors, --obj, --frames.
. "$ROOT/tests/lib.sh"
[ -x "$EAWTRACE" ] || skip "no $EAWTRACE"

expect_exit 0 "$EAWTRACE" --help && expect_msg "usage: eawtrace" && ok "--help exits 0"
[ -n "$("$EAWTRACE" --help 2>/dev/null)" ] || fail "--help prints to stdout"
expect_exit 0 "$EAWTRACE" --version && expect_msg "eawtrace 0." && ok "--version"
expect_exit 0 "$EAWTRACE" --list-scenes
for s in box atrium shadows sky glossy furnace; do
    case $OUT in *"$s "*) ;; *) fail "--list-scenes lacks $s" ;; esac
done

# Usage errors: exit 2 with a message that names the problem.
expect_exit 2 "$EAWTRACE" && expect_msg "no scene"
expect_exit 2 "$EAWTRACE" --scene box && expect_msg "no output"
expect_exit 2 "$EAWTRACE" --scene nosuch -o x.exr && expect_msg "unknown scene 'nosuch'"
expect_exit 2 "$EAWTRACE" --scene box --size 10 -o x.exr && expect_msg "--size wants WxH"
expect_exit 2 "$EAWTRACE" --scene box --spp 0 -o x.exr && expect_msg "--spp"
expect_exit 2 "$EAWTRACE" --scene box --seed -3 -o x.exr && expect_msg "--seed"
expect_exit 2 "$EAWTRACE" --scene box --bogus -o x.exr && expect_msg "unknown option: --bogus"
expect_exit 2 "$EAWTRACE" --scene box -o && expect_msg "needs a value"
expect_exit 2 "$EAWTRACE" --scene box --obj a.obj -o x.exr && expect_msg "exclude"
expect_exit 2 "$EAWTRACE" --scene furnace --scene-param rho=1.5 -o x.exr && expect_msg "rho"
[ ! -e x.exr ] || fail "a usage error left an output"

# Run-time failures: exit 1, nothing written.
expect_exit 1 "$EAWTRACE" --obj missing.obj -o x.exr && expect_msg "missing.obj"
mkdir -p ro && expect_exit 1 "$EAWTRACE" --scene box --size 8x8 --spp 1 -o nodir/x.exr
[ ! -e x.exr ] || fail "a failed run left an output"

# --obj: a two-triangle coloured quad and a tetrahedron with an MTL colour.
cat >m.mtl <<'MTL'
newmtl red
Kd 0.8 0.1 0.1
MTL
cat >m.obj <<'OBJ'
mtllib m.mtl
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
usemtl red
f 1 3 2
f 1 2 4
f 1 4 3
f 2/1/1 3 4
OBJ
expect_exit 0 "$EAWTRACE" --obj m.obj --size 24x24 --spp 4 -q -o obj.exr && ok "--obj renders"
$PY - obj.exr <<'PY' || fail "the OBJ's red Kd is visible"
import sys; sys.path.insert(0, "%s/tests/trace" % __import__("os").environ["ROOT"])
import exr_util as u, numpy as np
ch, _ = u.load(sys.argv[1]); d = u.vec(ch, "DiffCol", "RGB")
red = (np.abs(d[..., 0] - 0.8) < 1e-6) & (np.abs(d[..., 1] - 0.1) < 1e-6)
print("red pixels:", int(red.sum())); sys.exit(0 if red.sum() > 10 else 1)
PY
printf 'v 0 0 0\nf 1 2 3\n' >bad.obj
expect_exit 1 "$EAWTRACE" --obj bad.obj -o bad.exr && expect_msg "out of range"

# --frames: OUT_0001.exr ... with different noise and a moving camera.
expect_exit 0 "$EAWTRACE" --scene box --size 16x16 --spp 2 --frames 3 -q -o seq.exr
for f in seq_0001.exr seq_0002.exr seq_0003.exr; do [ -s $f ] || fail "missing $f"; done
[ ! -e seq.exr ] || fail "--frames also wrote seq.exr"
cmp -s seq_0001.exr seq_0002.exr && fail "frames 1 and 2 are identical"
$PY - seq_0001.exr seq_0003.exr <<'PY' || fail "the camera moves along the path"
import sys; sys.path.insert(0, "%s/tests/trace" % __import__("os").environ["ROOT"])
import exr_util as u, numpy as np
a = u.matrix(u.load(sys.argv[1])[1], "worldToCamera"); b = u.matrix(u.load(sys.argv[2])[1], "worldToCamera")
sys.exit(0 if np.abs(a - b).max() > 1e-3 else 1)
PY
# No progress line when stderr is not a terminal.
"$EAWTRACE" --scene box --size 8x8 --spp 1 -o p.exr 2>err.txt
[ ! -s err.txt ] || fail "progress or noise on a non-terminal stderr: $(cat err.txt)"
finish
