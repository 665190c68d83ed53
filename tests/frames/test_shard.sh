# test_shard.sh: shards (round robin and block, K/N and Slurm's variables) together do every frame
# exactly once, and their outputs are the full run's.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
N=7
mkseq in $N || { echo "cannot make the input frames"; exit 1; }
refs in $N ref || { echo "cannot denoise single frames"; exit 1; }

# frames_done JSONFILE: the frames a run reports as done, one per line.
frames_done() { $PY -c '
import json, sys
for l in open(sys.argv[1]):
    o = json.loads(l)
    if o.get("status") == "done": print(o["frame"])' "$1"; }

# Three shards of 1-7 in each mode. By hand: round robin gives 1,4,7 / 2,5 / 3,6; block gives
# runs of 2, 2 and 3 frames: 1,2 / 3,4 / 5,6,7.
for mode in roundrobin block; do
    rm -rf out; mkdir out; : >all.txt
    for k in 0 1 2; do
        "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --shard $k/3 \
            --shard-mode $mode --json >$mode$k.json 2>s.err || fail "shard $k/3 $mode: $(cat s.err)"
        frames_done $mode$k.json >>all.txt
    done
    sort -n all.txt | tr '\n' ' ' | grep -qx '1 2 3 4 5 6 7 ' ||
        fail "$mode: 3 shards did frames $(sort -n all.txt | tr '\n' ' ')"
    same_as_refs out/d_ ref 1 2 3 4 5 6 7
done
for want in "roundrobin0:1 4 7 " "roundrobin1:2 5 " "roundrobin2:3 6 " "block0:1 2 " "block1:3 4 " \
    "block2:5 6 7 "; do
    f=${want%%:*}
    [ "$(frames_done $f.json | tr '\n' ' ')" = "${want#*:}" ] || fail "$f did $(frames_done $f.json)"
done

# --shard auto as a Slurm array --array=1-3 would run it: tasks 1..3 are shards 0..2.
rm -rf out; mkdir out; : >all.txt
for id in 1 2 3; do
    SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=3 \
        SLURM_ARRAY_TASK_STEP=1 "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --shard auto \
        --json >a$id.json 2>a$id.err || fail "array task $id: $(cat a$id.err)"
    frames_done a$id.json >>all.txt
done
[ "$(frames_done a2.json | tr '\n' ' ')" = "2 5 " ] || fail "task 2 of 1-3: $(frames_done a2.json)"
sort -n all.txt | tr '\n' ' ' | grep -qx '1 2 3 4 5 6 7 ' || fail "array did $(sort -n all.txt | tr '\n' ' ')"
same_as_refs out/d_ ref 1 2 3 4 5 6 7
# Outside a job array, --shard auto does everything.
rm -rf out; mkdir out
env -u SLURM_ARRAY_TASK_ID "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --shard auto -q ||
    fail "--shard auto outside Slurm"
same_as_refs out/d_ ref 1 2 3 4 5 6 7
# More shards than frames: the extra ones have nothing to do and succeed.
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/e_####.exr' --frames 1-2 --shard 4/5 &&
    expect_msg "0 frames: 0 done"
finish
