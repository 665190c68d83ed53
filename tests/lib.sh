# tests/lib.sh: shared helpers for the shell tests (sourced; ROOT, BUILD, TEST_TMP come from tests/run).
set -u
: "${ROOT:?run through tests/run}" "${BUILD:?}" "${TEST_TMP:=$(mktemp -d)}"
EAWDENOISE=$BUILD/eawdenoise
EAWDIFF=$BUILD/eawdiff
EAWTRACE=$BUILD/eawtrace
PY=/usr/bin/python3   # Debian's interpreter: sees python3-numpy and python3-openimageio
fails=0

fail() { echo "FAIL: $*"; fails=$((fails+1)); }
ok() { echo "ok: $*"; }
skip() { echo "$*"; exit 77; }
need() { command -v "$1" >/dev/null 2>&1 || skip "needs $1"; }

# expect_exit CODE cmd...: runs cmd, stdout+stderr into $OUT, checks the exit status.
expect_exit() {
    want=$1; shift
    OUT=$("$@" 2>&1); got=$?
    if [ "$got" -ne "$want" ]; then fail "exit $got (wanted $want): $* :: $OUT"; return 1; fi
    return 0
}
# expect_msg STRING: the last expect_exit's output contains STRING.
expect_msg() {
    case $OUT in *"$1"*) return 0 ;; esac
    fail "message lacks '$1': $OUT"; return 1
}
finish() { [ "$fails" -eq 0 ] && { echo "all checks passed"; exit 0; }; echo "$fails failure(s)"; exit 1; }
# tmpname KEY PID [N [START]]: the base name that process PID, on this host and in this PID
# namespace, gives its temporary number N (default 0) of a target whose key is KEY (its base
# name, up to 199 bytes), as src/imageio_tmp.c makes it. START is the writer's start time in
# clock ticks after boot, read from /proc/PID/stat when not given (0 when there is no such
# process).
tmpname() {
    $PY - "$@" <<'PY'
import os, sys
target, pid = sys.argv[1], int(sys.argv[2])
def ns(name):
    try:
        st = os.stat("/proc/self/ns/" + name)
        return "%d:%d" % (st.st_dev, st.st_ino)
    except OSError:
        return "-"
with open("/proc/sys/kernel/random/boot_id") as f:
    boot = f.readline().rstrip("\n")
text = "%s\n%s\n%s\n%s\n" % (os.uname().nodename, boot, ns("pid"), ns("time"))
h = 14695981039346656037
for c in os.fsencode(text):
    h = ((h ^ c) * 1099511628211) % (1 << 64)
n = int(sys.argv[3]) if len(sys.argv) > 3 else 0
if len(sys.argv) > 4:
    start = int(sys.argv[4])
else:
    try:
        with open("/proc/%d/stat" % pid) as f:
            start = int(f.read().rsplit(")", 1)[1].split()[19])
    except OSError:
        start = 0
print(".%s.eawtmp-%016x-%d-%d-%d" % (target, h, pid, start, n))
PY
}
