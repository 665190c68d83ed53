# test_missing.sh: an absent frame under --missing error and skip, frames past the end, and a
# corrupt frame in the middle: the others are done, the bad one is reported, the status says so.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
mkseq in 5 || { echo "cannot make the input frames"; exit 1; }
refs in 5 ref || { echo "cannot denoise single frames"; exit 1; }
mv in/in_0003.exr absent_0003.exr
mkdir out

# Default --missing error: frame 3 fails, 1 2 4 5 are done, exit 1.
expect_exit 1 "$EAWDENOISE" 'in/in_####.exr' -o 'out/e_####.exr' --frames 1-5 &&
    expect_msg "eawdenoise: in/in_0003.exr: No such file or directory (frame 3" &&
    expect_msg "5 frames: 4 done, 0 skipped (existing), 0 missing, 1 failed" &&
    expect_msg "failed frames: 3"
same_as_refs out/e_ ref 1 2 4 5
[ -e out/e_0003.exr ] && fail "an output for the missing frame"
# Without --frames the range is 1..5 from the files there; the hole at 3 is still reported.
expect_exit 1 "$EAWDENOISE" 'in/in_####.exr' -o 'out/h_####.exr' &&
    expect_msg "in/in_0003.exr: No such file or directory" && expect_msg "1 failed"
same_as_refs out/h_ ref 1 2 4 5

# --missing skip: passed over, exit 0; frames past the end of the shot too (farm chunks).
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/s_####.exr' --frames 1-8 --missing skip &&
    expect_msg "eawdenoise: frame 3: skipped, in/in_0003.exr does not exist" &&
    expect_msg "8 frames: 4 done, 0 skipped (existing), 4 missing, 0 failed"
same_as_refs out/s_ ref 1 2 4 5
"$EAWDENOISE" 'in/in_####.exr' -o 'out/j_####.exr' --frames 2-3 --missing skip --json >m.json 2>/dev/null
$PY - m.json <<'PY' || fail "--json for a missing frame"
import json, sys
o = [json.loads(l) for l in open(sys.argv[1])]
assert o[0]["status"] == "done" and o[1]["frame"] == 3 and o[1]["status"] == "missing", o
assert o[1]["file"] == "in/in_0003.exr", o[1]
assert o[2]["summary"]["missing"] == 1 and o[2]["summary"]["failed"] == 0, o[2]
PY
"$EAWDENOISE" 'in/in_####.exr' -o 'out/k_####.exr' --frames 2-3 --json >k.json 2>/dev/null
$PY -c '
import json, sys
o = [json.loads(l) for l in open(sys.argv[1])]
assert o[1]["status"] == "failed" and "No such file" in o[1]["error"], o[1]
assert o[2]["summary"]["failed_frames"] == [3], o[2]' k.json || fail "--json for a failed frame"

mv absent_0003.exr in/in_0003.exr
rm -rf out; mkdir out

# A corrupt frame in the middle: truncated, and one that is not an EXR at all.
head -c 3000 in/in_0003.exr >bad.exr && mv bad.exr in/in_0003.exr
printf 'not an exr\n' >in/in_0004.exr
expect_exit 1 "$EAWDENOISE" 'in/in_####.exr' -o 'out/c_####.exr' --frames 1-5 &&
    expect_msg "eawdenoise: in/in_0003.exr: " && expect_msg "(frame 3)" &&
    expect_msg "eawdenoise: in/in_0004.exr: " && expect_msg "not an OpenEXR file" &&
    expect_msg "5 frames: 3 done, 0 skipped (existing), 0 missing, 2 failed" &&
    expect_msg "failed frames: 3,4"
same_as_refs out/c_ ref 1 2 5
[ -e out/c_0003.exr ] || [ -e out/c_0004.exr ] && fail "output for a corrupt frame"
no_temps out
finish
