# test_many_dirs.sh: a second signal removes this run's temporary wherever it is: with a
# directory per frame (-o 'md/o_####/f.exr', 80 frames) a write in flight in the 75th directory
# left its temporary before (only the first 64 output directories were watched).
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
N=80 BIG=75
mkseq small 1 || { echo "cannot make the input frames"; exit 1; }
mkdir in
mkbig in/f_00$BIG.exr
for i in $(seq 1 $N); do
    f=in/f_$(printf %04d "$i").exr
    [ -e "$f" ] || cp small/in_0001.exr "$f"
    mkdir -p "md/o_$(printf %04d "$i")" # outputs go into existing directories
done
dfl "$EAWDENOISE" 'in/f_####.exr' -o 'md/o_####/f.exr' --frames 1-$N 2>run.err &
pid=$!
wait_temp md/o_00$BIG || fail "no temporary seen in md/o_00$BIG"
# The first signal lets the write in flight go on; the second removes it and ends the run.
kill -TERM $pid
sleep 0.1
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 143 ] || fail "exit $rc, wanted 143: $(tail -n 3 run.err)"
left=$(ls -a md/* | grep eawtmp)
[ -z "$left" ] && ok "two signals during the write of frame $BIG: no temporary in $N directories" ||
    fail "temporaries left: $left"
[ ! -e md/o_00$BIG/f.exr ] || fail "frame $BIG's output exists, so the signals came too late"
finish
