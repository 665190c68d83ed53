# test_tmp_owner.sh: a run removes a leftover temporary only when its writer is known gone: one
# written on this host, in this PID namespace, by a pid that no longer runs or that a later
# process has been given. One from another host or PID namespace (or of the earlier name form,
# which does not say) is left alone, however dead its pid looks here, until it is a day old.
# Before, any leftover whose pid was not running here went: a render node's frame in progress,
# written into the same directory over NFS.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
mkseq in 3 || { echo "cannot make the input frames"; exit 1; }
mkdir out
dead=4194400 # above Linux's pid_max (2^22): no process here
OTHER=0123456789abcdef
sleep 60 & live=$!
# Another host's writer, in the earlier form and in this one, fresh and two days old; this
# host's, dead, alive, and a pid reused (the live pid with another start time).
old_fresh=".in_0001.exr.eawtmp-$dead-0" old_aged=".in_0002.exr.eawtmp-$dead-1"
far_fresh=".in_0001.exr.eawtmp-$OTHER-$dead-7-2" far_aged=".in_0003.exr.eawtmp-$OTHER-$dead-7-3"
here_dead=$(tmpname in_0002.exr $dead 4 1) here_live=$(tmpname in_0003.exr $live 5)
here_reused=$(tmpname in_0001.exr $live 6 1)
for t in "$old_fresh" "$old_aged" "$far_fresh" "$far_aged" "$here_dead" "$here_live" "$here_reused"; do
    touch "out/$t"
done
touch -d '2 days ago' "out/$old_aged" "out/$far_aged"
expect_exit 0 "$EAWDENOISE" 'in/in_####.exr' -o 'out/in_####.exr' --frames 1-3 &&
    expect_msg "out/$here_dead: removed the temporary of a run that was killed" &&
    expect_msg "out/$old_aged: removed a temporary unmodified for over 24 hours"
[ -e "out/$old_fresh" ] && [ -e "out/$far_fresh" ] &&
    ok "another host's fresh temporaries kept (earlier form and this one)" ||
    fail "another host's fresh temporary removed: $(ls -A out)"
[ ! -e "out/$old_aged" ] && [ ! -e "out/$far_aged" ] &&
    ok "another host's temporaries two days old removed" || fail "aged ones kept: $(ls -A out)"
[ ! -e "out/$here_dead" ] && ok "this host's dead writer's removed" || fail "dead writer's kept"
[ -e "out/$here_live" ] && ok "this host's live writer's kept" || fail "live writer's removed"
if [ -r /proc/$live/stat ]; then
    [ ! -e "out/$here_reused" ] && ok "a pid reused by a later process: removed" ||
        fail "a reused pid's temporary kept"
fi
for i in 1 2 3; do [ -s out/in_000$i.exr ] || fail "frame $i not written"; done

# A single-file run judges its output's leftovers alike.
rm -f out/.*eawtmp*
touch "out/.one.exr.eawtmp-$dead-0" "out/.one.exr.eawtmp-$OTHER-$dead-1-1"
expect_exit 0 "$EAWDENOISE" in/in_0001.exr -o out/one.exr && [ -e "out/.one.exr.eawtmp-$dead-0" ] &&
    [ -e "out/.one.exr.eawtmp-$OTHER-$dead-1-1" ] && ok "single file: another host's kept" ||
    fail "single file: another host's removed: $(ls -A out)"
kill $live 2>/dev/null; wait $live 2>/dev/null
finish
