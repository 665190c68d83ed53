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
