# test_hup_quit.sh: SIGHUP (an ssh or tmux session gone) and SIGQUIT during a write leave no
# temporary: a single-file run removes it and dies of the signal (129, 131); a sequence stops
# after the write in flight on SIGHUP as on SIGTERM (exit 129, the summary says so) and removes
# it on SIGQUIT before dumping core (131). Both were left on disk before. So do SIGPIPE, SIGXCPU
# and SIGXFSZ (ulimit -f reached by the write itself): the run dies of them (141, 152, 153) as
# by default, its temporary gone.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
ulimit -c 0 # SIGQUIT's core
mkdir in
mkbig in/b_0001.exr
cp in/b_0001.exr in/b_0002.exr && cp in/b_0001.exr in/b_0003.exr
"$EAWDENOISE" in/b_0001.exr -o ref.exr -q || { echo "cannot denoise the frame"; exit 1; }

# one SIG WANT cmd...: runs cmd, sends SIG while a temporary is in out/, wants exit WANT.
one() {
    sig=$1 want=$2; shift 2
    rm -rf out; mkdir out
    dfl "$@" 2>sig.err &
    pid=$!
    if ! wait_temp out; then
        fail "SIG$sig: no temporary seen"; wait $pid; return 1
    fi
    kill -$sig $pid
    wait $pid; rc=$?
    [ $rc -eq $want ] || fail "SIG$sig: exit $rc, wanted $want: $* :: $(cat sig.err)"
    if ls -a out | grep -q eawtmp; then
        fail "SIG$sig: temporary left: $(ls -a out | grep eawtmp) ($*)"; return 1
    fi
    return 0
}

one HUP 129 "$EAWDENOISE" in/b_0001.exr -o out/x.exr && [ ! -e out/x.exr ] &&
    ok "single file, SIGHUP: no temporary, exit 129"
one QUIT 131 "$EAWDENOISE" in/b_0001.exr -o out/x.exr && [ ! -e out/x.exr ] &&
    ok "single file, SIGQUIT: no temporary, exit 131"
one PIPE 141 "$EAWDENOISE" in/b_0001.exr -o out/x.exr && [ ! -e out/x.exr ] &&
    ok "single file, SIGPIPE: no temporary, exit 141"
one XCPU 152 "$EAWDENOISE" in/b_0001.exr -o out/x.exr && [ ! -e out/x.exr ] &&
    ok "single file, SIGXCPU: no temporary, exit 152"
one XCPU 152 "$EAWDENOISE" 'in/b_####.exr' -o 'out/d_####.exr' --frames 1-3 &&
    ok "sequence, SIGXCPU: no temporary, exit 152"
# The file-size limit: the write's own growth past it raises SIGXFSZ (its default action kills).
rm -rf out; mkdir out
(ulimit -f 64; dfl "$EAWDENOISE" in/b_0001.exr -o out/x.exr 2>xfsz.err); rc=$?
[ $rc -eq 153 ] || fail "ulimit -f: exit $rc, wanted 153 (SIGXFSZ): $(cat xfsz.err)"
if ls -a out | grep -q eawtmp; then
    fail "SIGXFSZ: temporary left: $(ls -a out | grep eawtmp)"
elif [ -e out/x.exr ]; then
    fail "SIGXFSZ: an output was left: $(ls -l out/x.exr)"
elif [ $rc -eq 153 ]; then
    ok "ulimit -f: dies of SIGXFSZ (153), no temporary, no output"
fi
if one HUP 129 "$EAWDENOISE" 'in/b_####.exr' -o 'out/d_####.exr' --frames 1-3; then
    grep -q "stopped by SIGHUP" sig.err || fail "SIGHUP: the summary does not say so: $(cat sig.err)"
    # The write in flight ran to its rename; the frames after it were not started.
    cmp -s out/d_0001.exr ref.exr && [ ! -e out/d_0003.exr ] && ok "sequence, SIGHUP: stopped after the write in flight, exit 129" ||
        fail "sequence, SIGHUP: outputs $(ls out)"
fi
# --json's summary names the signal.
if one HUP 129 /bin/sh -c "exec \"$EAWDENOISE\" 'in/b_####.exr' -o 'out/d_####.exr' --frames 1-3 --json >hup.json"; then
    grep -q '"signal": "SIGHUP"' hup.json && ok "--json summary: signal SIGHUP" ||
        fail "--json summary after SIGHUP: $(tail -n 1 hup.json)"
fi
one QUIT 131 "$EAWDENOISE" 'in/b_####.exr' -o 'out/d_####.exr' --frames 1-3 &&
    ok "sequence, SIGQUIT: no temporary, exit 131"
# A SIGHUP ignored by whoever started the run (nohup) stays ignored.
rm -rf out; mkdir out
expect_exit 0 $PY -c 'import os, signal, sys, time
signal.signal(signal.SIGHUP, signal.SIG_IGN)
pid = os.fork()
if pid == 0:
    os.execv(sys.argv[1], sys.argv[1:])
while not [n for n in os.listdir("out") if "eawtmp" in n]:
    time.sleep(0.01)
os.kill(pid, signal.SIGHUP)
sys.exit(os.waitpid(pid, 0)[1] >> 8)' "$EAWDENOISE" 'in/b_####.exr' -o 'out/d_####.exr' --frames 1-2 -q &&
    [ -s out/d_0002.exr ] && ok "nohup: SIGHUP ignored, the run goes on"
no_temps out
finish
