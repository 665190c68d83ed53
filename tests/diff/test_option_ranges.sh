#!/bin/sh
# test_option_ranges.sh: --ppd is bounded (1 to 1000: its filter radius grows with it, 1e9 asked
# for 18 GB), a bad --diff-max or --peak is one message, --fail on a metric turned off is a usage
# error rather than a certain exit 1, and --help names the thresholds as the user writes them.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
mkdir keep && cp ref.exr noisy.exr keep/
H="; see 'eawdiff --help'"
# refused MESSAGE ARGS...: exit 2, exactly MESSAGE (one line), no d.png, inputs unchanged.
refused() {
    msg=$1
    shift
    rm -f d.png # each case on its own, even after a failed one
    expect_exit 2 "$EAWDIFF" --diff-image d.png "$@" ref.exr noisy.exr || return 1
    [ "$OUT" = "$msg" ] || { fail "$*: said '$OUT', wanted '$msg'"; return 1; }
    [ ! -e d.png ] || { fail "$*: d.png written"; rm -f d.png; return 1; }
    cmp -s ref.exr keep/ref.exr && cmp -s noisy.exr keep/noisy.exr || { fail "$*: input changed"; return 1; }
    ok "$*: exit 2"
}
ppd() { refused "eawdiff: --ppd: '$1' is not a number from 1 to 1000$H" --ppd "$1"; }

ppd 1000.5
ppd 0.5
ppd inf
# 1e5 took 2 s before the bound; 1e9 (18 GB) is only tried once 1e5 is known to be refused.
ppd 1e5 && ppd 1e9
expect_exit 0 "$EAWDIFF" --no-ssim --ppd 1000 ref.exr noisy.exr && ok "--ppd 1000 accepted"
expect_exit 0 "$EAWDIFF" --no-ssim --ppd 1 ref.exr noisy.exr && ok "--ppd 1 accepted"

# Each was two contradictory lines ("not a number of at least 0", then "must be above 0").
refused "eawdiff: --diff-max: '-1' is not a number above 0$H" --diff-max -1
refused "eawdiff: --diff-max: '0' is not a number above 0$H" --diff-max 0
refused "eawdiff: --diff-max: 'x' is not a number above 0$H" --diff-max x
refused "eawdiff: --peak: '0' is not a number above 0$H" --peak 0
refused "eawdiff: --peak: '-1' is not a number above 0$H" --peak -1
refused "eawdiff: --fail: 'abc' is not a number$H" --fail rmse=abc

# A threshold on a metric that is not computed could only ever exit 1.
M="the metric is not computed, so the threshold could never pass; drop one of them$H"
refused "eawdiff: --fail flip and --no-flip: $M" --fail flip=0.5 --no-flip
refused "eawdiff: --fail flip and --no-flip: $M" --no-flip --fail FLIP=0.5
refused "eawdiff: --fail ssim and --no-ssim: $M" --no-ssim --fail ssim=0.1
# the other metric still gates: identical images are within any ssim threshold without FLIP
expect_exit 0 "$EAWDIFF" --no-flip --fail ssim=0.999 ref.exr ref.exr && ok "--no-flip with --fail ssim: 0"
expect_exit 1 "$EAWDIFF" --no-ssim --fail flip=0 ref.exr noisy.exr && ok "--no-ssim with --fail flip: 1"

# --help: the footer says what the user writes (it said "eaw_diff_threshold"), --ppd its range.
"$EAWDIFF" --help >help.txt || fail "--help exit $?"
grep -q "eaw_" help.txt && fail "--help shows an internal name: $(grep eaw_ help.txt)"
grep -q "^Exit status: 0 within all --fail thresholds, 1 above one, 2 trouble" help.txt &&
    grep -q -- "--ppd N .*1 to 1000" help.txt && ok "--help footer and --ppd" || fail "--help text"
finish
