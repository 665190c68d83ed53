# test_sequence.sh: a sequence run gives each frame byte-identical to denoising it alone, with
# every pattern syntax, frames found on disk, per-frame log lines, --json and a TTY progress line.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
mkseq in 6 || { echo "cannot make the input frames"; exit 1; }
echo "frames from: $SEQ_SOURCE"
refs in 6 ref || { echo "cannot denoise single frames"; exit 1; }
mkdir out

# --frames with #### patterns; the default pipelined run and the serial one (depth 1).
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-6 && ok "1-6 ran"
same_as_refs out/d_ ref 1 2 3 4 5 6
no_temps out
echo "$OUT" | grep -c '^eawdenoise: frame [0-9]*: in/in_[0-9]*.exr -> out/d_[0-9]*.exr' |
    grep -qx 6 || fail "not one log line per frame: $OUT"
expect_msg "eawdenoise: 6 frames: 6 done, 0 skipped (existing), 0 missing, 0 failed"
expect_msg "frames/s"
rm -rf out; mkdir out
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-6 --pipeline-depth 1
same_as_refs out/d_ ref 1 2 3 4 5 6
rm -rf out

# The output directory must exist, as for single files: frames fail, the run says so.
expect_exit 1 "$EAWDENOISE" 'in/in_####.exr' -o 'nodir/d_####.exr' --frames 1-2 &&
    expect_msg "eawdenoise: nodir/d_0001.exr: " && expect_msg "(frame 1)" &&
    expect_msg "2 failed" && expect_msg "failed frames: 1,2"
mkdir -p out

# Without --frames the range is that of the files that exist; %04d, @@@@ and a step.
expect_exit 0 "$EAWDENOISE" 'in/in_%04d.exr' -o 'out/p_@@@@.exr' && expect_msg "6 frames: 6 done"
same_as_refs out/p_ ref 1 2 3 4 5 6
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/s_#.exr' --frames 1-6x2
for f in 1 3 5; do cmp -s out/s_$f.exr ref/ref_000$f.exr || fail "1-6x2: frame $f"; done
[ -e out/s_2.exr ] || [ -e out/s_4.exr ] || [ -e out/s_6.exr ] && fail "1-6x2 wrote an even frame"
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/y_####.exr' --frames 1-6y3
ls out | grep '^y_' | tr '\n' ' ' | grep -qx 'y_0002.exr y_0003.exr y_0005.exr y_0006.exr ' ||
    fail "1-6y3 wrote $(ls out | grep '^y_' | tr '\n' ' ')"
rm -rf out; mkdir out

# --json: one object per frame and a summary, all parseable, frames in order.
"$EAWDENOISE" 'in/in_####.exr' -o 'out/j_####.exr' --frames 2,4-5 --json >run.json 2>run.err ||
    fail "--json run failed: $(cat run.err)"
$PY - run.json <<'PY' || fail "--json objects"
import json, sys
objs = [json.loads(l) for l in open(sys.argv[1])]
frames = [o for o in objs if "frame" in o]
assert [o["frame"] for o in frames] == [2, 4, 5], frames
assert all(o["status"] == "done" for o in frames)
assert frames[0]["output"] == "out/j_0002.exr" and frames[0]["input"] == "in/in_0002.exr"
assert frames[0]["report"]["width"] > 0 and "seconds" in frames[0]["report"]
s = objs[-1]["summary"]
assert (s["frames"], s["done"], s["skipped"], s["missing"], s["failed"]) == (3, 3, 0, 0, 0), s
assert s["failed_frames"] == [] and s["signal"] is None and s["seconds"] > 0
print("json ok")
PY
rm -rf out; mkdir out

# On a terminal: a progress line with done/total, frames/s and ETA instead of per-frame lines.
if command -v script >/dev/null 2>&1; then
    script -qec "'$EAWDENOISE' 'in/in_####.exr' -o 'out/t_####.exr' --frames 1-3" tty.log \
        >/dev/null 2>&1 </dev/null || fail "run on a pty failed: $(cat tty.log)"
    grep -q '3/3 frames (100%), [0-9.]* frames/s, ETA [0-9]*s' tty.log ||
        fail "no progress line: $(cat -v tty.log)"
    grep -q 'eawdenoise: frame 1:' tty.log && fail "per-frame log lines on a terminal"
    grep -q '3 frames: 3 done' tty.log || fail "no summary on a terminal"
    same_as_refs out/t_ ref 1 2 3
else
    echo "no script(1): progress line not checked"
fi
finish
