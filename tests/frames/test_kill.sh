# test_kill.sh: kill -9 a sequence at random moments, several times, then rerun with
# --skip-existing until done: the outputs are byte-identical to an uninterrupted run and no
# partial or temporary file remains. Also SIGTERM/SIGINT (clean stop, exit 128+N, no temporary)
# and the cleaning of leftovers by their writer's pid (test_tmp_owner.sh: by host and age).
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
N=24
mkseq in $N 96x64 || { echo "cannot make the input frames"; exit 1; }
run_seq() { "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --skip-existing -q; }

# The uninterrupted run, and how long it takes.
mkdir full
t0=$(date +%s.%N)
"$EAWDENOISE" 'in/in_####.exr' -o 'full/d_####.exr' --frames 1-$N -q ||
    { echo "uninterrupted run failed"; exit 1; }
T=$(echo "$(date +%s.%N) $t0" | awk '{print $1 - $2}')
echo "uninterrupted: $T s for $N frames"

# complete_only: every output present is byte-identical to the uninterrupted one.
complete_only() {
    for f in out/d_*.exr; do
        [ -e "$f" ] || continue
        cmp -s "$f" "full/$(basename "$f")" || fail "$1: partial or wrong output $f"
    done
}

mkdir out
SEED=${KILL_SEED:-$(od -An -N2 -tu2 /dev/urandom | tr -d ' ')}
echo "kill seed $SEED"
hits=0 round=0 tries=0
while [ $round -lt 6 ] && [ $tries -lt 40 ]; do
    tries=$((tries + 1))
    # A random moment of what is left: after a random count of frames more are out (polled),
    # plus a random part of one frame's time, so that the kill lands anywhere in a frame.
    before=$(ls out | grep -c '^d_')
    left=$((N - before))
    [ $left -gt 1 ] || break
    set -- $(awk -v s=$SEED -v r=$round -v t="$T" -v f=$left -v n=$N \
        'BEGIN { srand(s + r); printf "%d %.3f", int(rand() * (f - 1)), rand() * t / n }')
    more=$1 d=$2
    "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --skip-existing -q 2>/dev/null &
    pid=$!
    i=0
    while [ "$(ls out | grep -c '^d_')" -lt $((before + more)) ] && [ $i -lt 1200 ]; do
        sleep 0.02; i=$((i + 1))
    done
    sleep "$d"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
    done_now=$(ls out | grep -c '^d_')
    [ "$done_now" -lt $N ] && hits=$((hits + 1))
    complete_only "after kill $round"
    if [ $hits -eq 0 ] && [ "$done_now" -eq $N ]; then
        # The run ended before the kill (a short frame, a fast machine): start the sequence
        # again, so that the kills still land somewhere in it.
        echo "round $round: the run finished before the kill; again from no output"
        rm -f out/d_*.exr
        round=$((round + 1))
        continue
    fi
    echo "round $round: killed after $more more frames + ${d}s: $done_now done, $(ls -a out | grep -c eawtmp) temporaries"
    round=$((round + 1))
done
[ $hits -ge 1 ] || fail "no kill landed while the run was going"
tries=0
until run_seq; do
    tries=$((tries + 1))
    [ $tries -lt 5 ] || { fail "the reruns do not finish"; break; }
done
for i in $(seq 1 $N); do
    f=$(printf d_%04d.exr "$i")
    cmp -s "out/$f" "full/$f" || fail "after the reruns, $f differs from the uninterrupted run"
done
no_temps out
ok "killed $hits times; outputs identical after the reruns"

# Leftovers: removed when their writer is gone and they are this run's frames; kept otherwise.
# Named as a writer on this host and in this PID namespace names them (tests/lib.sh tmpname).
sleep 30 & live=$!
dead=4194400  # above Linux's pid_max (2^22): never a running process
rm -f out/d_0002.exr out/d_0003.exr
t_dead=$(tmpname d_0002.exr $dead 0 1) t_live=$(tmpname d_0003.exr $live 1)
t_other=$(tmpname d_0099.exr $dead 2 1) t_file=$(tmpname other.exr $dead 3 1)
touch "out/$t_dead" "out/$t_live" "out/$t_other" "out/$t_file"
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 2 --skip-existing &&
    expect_msg "out/$t_dead: removed the temporary of a run that was killed"
[ -e "out/$t_dead" ] && fail "a dead writer's temporary stayed"
[ -e "out/$t_live" ] || fail "a running writer's temporary was removed"
[ -e "out/$t_other" ] || fail "another run's frame's temporary was removed"
[ -e "out/$t_file" ] || fail "another file's temporary was removed"
kill $live 2>/dev/null; wait $live 2>/dev/null
rm -f "out/$t_live" "out/$t_other" "out/$t_file"
# A single-file run cleans its own target's leftovers too.
t_one=$(tmpname one.exr $dead 0 1)
touch "out/$t_one"
expect_exit 0 "$EAWDENOISE" in/in_0001.exr -o out/one.exr && [ ! -e "out/$t_one" ] ||
    fail "single-file run kept its target's leftover"
rm -f out/one.exr
"$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --skip-existing -q
no_temps out

# SIGTERM and SIGINT mid-run: the run stops after the write in flight, exit 128+N, no
# temporary, every output complete; a rerun with --skip-existing finishes the rest.
for sig in TERM INT; do
    rm -rf out; mkdir out
    # Background jobs of sh ignore SIGINT; python resets it before exec.
    $PY -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execv(sys.argv[1], sys.argv[1:])' \
        "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --skip-existing 2>sig.err &
    pid=$!
    # Once the first frame is out the handlers are surely in place (a signal before main
    # would just end the process, which proves nothing).
    i=0
    while [ ! -e out/d_0001.exr ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i + 1)); done
    kill -$sig $pid
    wait $pid; rc=$?
    case $sig in TERM) want=143 ;; INT) want=130 ;; esac
    if grep -q "stopped by SIG$sig" sig.err; then
        [ $rc -eq $want ] || fail "SIG$sig: exit $rc, wanted $want"
        ok "SIG$sig: stopped cleanly: $(grep 'frames:' sig.err)"
    elif [ $rc -ne 0 ]; then
        fail "SIG$sig: exit $rc without the summary: $(cat sig.err)"
    fi
    no_temps out
    complete_only "after SIG$sig"
    expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N --skip-existing
    for i in $(seq 1 $N); do
        f=$(printf d_%04d.exr "$i")
        cmp -s "out/$f" "full/$f" || fail "SIG$sig then rerun: $f differs"
    done
done

# Two signals: the second ends the run at once, and still leaves no temporary.
rm -rf out; mkdir out
"$EAWDENOISE" 'in/in_####.exr' -o 'out/d_####.exr' --frames 1-$N 2>/dev/null &
pid=$!
sleep "$(awk -v t="$T" 'BEGIN { printf "%.3f", t / 3 }')"
kill -TERM $pid; kill -TERM $pid 2>/dev/null
wait $pid
no_temps out
complete_only "after two SIGTERMs"
finish
