# test_containers.sh: runs in PID namespaces of their own (containers, where every process may
# be pid 1) sharing an output directory leave each other's temporaries alone. Before, a run
# removed at its end every ".eawtmp-<its pid>-" file, and at its start took a leftover of its own
# pid for one of its own not yet written: another container's frame in progress. Two such runs
# writing the same frame gave their temporaries the same name, and both failed. Needs root
# (unshare -p).
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
need unshare
unshare -pf --mount-proc true 2>/dev/null || skip "unshare -pf --mount-proc is not permitted (needs root)"
ns() { unshare -pf --mount-proc "$@"; }
mkseq in 3 || { echo "cannot make the input frames"; exit 1; }

# Another container's pid 1 has a temporary of frame 3 (not this run's) and of frame 2 (this
# run's): in the earlier name form, and in this one from another namespace.
mkdir o2
echo partial >o2/.in_0003.exr.eawtmp-1-0
echo partial >o2/.in_0002.exr.eawtmp-1-0
echo partial >o2/.in_0002.exr.eawtmp-0123456789abcdef-1-100-0
expect_exit 0 ns "$EAWDENOISE" 'in/in_####.exr' -o 'o2/in_####.exr' --frames 1-2 -q
[ -e o2/.in_0003.exr.eawtmp-1-0 ] && ok "another frame's temporary of a pid 1 kept" ||
    fail "the end of the run removed another container's temporary of pid 1: $(ls -A o2)"
[ -e o2/.in_0002.exr.eawtmp-1-0 ] && [ -e o2/.in_0002.exr.eawtmp-0123456789abcdef-1-100-0 ] &&
    ok "this run's frame's temporaries of another pid 1 kept" ||
    fail "the start of the run took another container's pid 1 for its own: $(ls -A o2)"
[ -s o2/in_0001.exr ] && [ -s o2/in_0002.exr ] || fail "frames not written: $(ls -A o2)"
# A leftover of this namespace's own dead writer still goes (judged inside the namespace).
rm -f o2/.*eawtmp* o2/in_0001.exr
expect_exit 0 ns sh -c '. "$ROOT/tests/lib.sh"; touch "o2/$(tmpname in_0001.exr 4194400 0 1)" &&
    "$EAWDENOISE" "in/in_####.exr" -o "o2/in_####.exr" --frames 1 -q' &&
    [ -z "$(ls -A o2 | grep eawtmp)" ] && ok "this namespace's dead writer's temporary removed" ||
    fail "this namespace's dead writer's temporary: $(ls -A o2)"

# Two containers write the same frame at once (--skip-existing, a requeued job): the first is
# stopped while its temporary is on disk, the second runs to the end, the first goes on.
mkdir big ob
mkbig big/b_0001.exr
"$EAWDENOISE" big/b_0001.exr -o ref.exr -q || { echo "cannot denoise the frame"; exit 1; }
unshare -pf --mount-proc "$EAWDENOISE" 'big/b_####.exr' -o 'ob/b_####.exr' --frames 1 \
    --skip-existing -q 2>a.err &
upid=$! # unshare's pid; its child is the run
if wait_temp ob; then
    a=$(cat /proc/$upid/task/$upid/children 2>/dev/null || pgrep -P $upid)
    kill -STOP $a
    first=$(ls -a ob | grep eawtmp)
    expect_exit 0 ns "$EAWDENOISE" 'big/b_####.exr' -o 'ob/b_####.exr' --frames 1 \
        --skip-existing -q && ok "the second container's run succeeded"
    [ -e "ob/$first" ] && ok "the first container's temporary outlived the second run" ||
        fail "the second run removed the first's temporary $first"
    kill -CONT $a
    wait $upid; rc=$?
    [ $rc -eq 0 ] && ok "the first container's run succeeded" ||
        fail "the first run: exit $rc: $(cat a.err)"
    cmp -s ob/b_0001.exr ref.exr || fail "the frame differs from denoising it alone"
else
    fail "no temporary seen"; wait $upid
fi
no_temps ob
finish
