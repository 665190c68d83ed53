#!/bin/sh
# test_picture_cleanup.sh: a run that ends in trouble (exit 2) removes the pictures it wrote, so a
# damaged test image after the first never leaves the pictures of only some tests; exit 0 and 1
# keep them.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
size=$(wc -c <noisy.exr)
head -c $((size / 2)) noisy.exr >bad.exr # truncated: the header reads, the pixels do not
mkdir keep && cp ref.exr noisy.exr offset.exr bad.exr keep/
unchanged() {
    for f in ref.exr noisy.exr offset.exr bad.exr; do
        cmp -s "$f" "keep/$f" || return 1
    done
}
empty() { [ -d "$1" ] && [ -z "$(ls -A "$1")" ]; }

mkdir p1
expect_exit 2 "$EAWDIFF" --diff-image p1/part.png ref.exr noisy.exr offset.exr bad.exr &&
    expect_msg "eawdiff: bad.exr: " && expect_msg "the file may be damaged" && empty p1 && unchanged &&
    ok "damaged third test: part.1.png, part.2.png removed" || fail "damaged third test: p1 has $(ls -A p1)"

mkdir p2
expect_exit 2 "$EAWDIFF" --diff-image p2/d.png --montage p2/m.png ref.exr noisy.exr bad.exr &&
    expect_msg "eawdiff: bad.exr: " && empty p2 && unchanged &&
    ok "damaged second test: d.1.png, m.1.png removed" || fail "damaged second test: p2 has $(ls -A p2)"

# The montage of the first test cannot be written: the error map written just before goes too.
mkdir p3
expect_exit 2 "$EAWDIFF" --diff-image p3/d.png --montage /nonexistent-dir/m.png ref.exr noisy.exr &&
    expect_msg "eawdiff: /nonexistent-dir/m.png: " && empty p3 && unchanged &&
    ok "unwritable montage: the error map removed" || fail "unwritable montage: p3 has $(ls -A p3)"

# Pictures of an earlier run that this run replaced go with it; one it did not write stays.
mkdir p4
"$EAWDIFF" --diff-image p4/e.png ref.exr noisy.exr offset.exr noisy.exr >/dev/null || fail "first run exit $?"
[ -s p4/e.1.png ] && [ -s p4/e.2.png ] && [ -s p4/e.3.png ] || fail "first run wrote no pictures"
cp p4/e.3.png e3.keep
expect_exit 2 "$EAWDIFF" --diff-image p4/e.png ref.exr noisy.exr offset.exr bad.exr &&
    [ "$(ls -A p4)" = e.3.png ] && cmp -s p4/e.3.png e3.keep &&
    ok "rerun ending in trouble removes e.1.png, e.2.png" || fail "rerun: p4 has $(ls -A p4)"

# Exit 1 (above a threshold) and 0 keep every picture.
mkdir p5
expect_exit 1 "$EAWDIFF" --fail rmse=0.1 --diff-image p5/k.png --montage p5/s.png ref.exr noisy.exr \
    offset.exr && [ -s p5/k.1.png ] && [ -s p5/k.2.png ] && [ -s p5/s.1.png ] && [ -s p5/s.2.png ] &&
    [ "$(ls -A p5 | wc -l)" -eq 4 ] && unchanged && ok "exit 1 keeps the pictures" || fail "exit 1"
mkdir p6
expect_exit 0 "$EAWDIFF" --diff-image p6/k.png ref.exr noisy.exr && [ -s p6/k.png ] &&
    [ "$(ls -A p6)" = k.png ] && ok "exit 0 keeps the picture" || fail "exit 0"

# A killed run's temporary pictures (named as every atomic write's: tmpfiles.c, tests/lib.sh
# tmpname; pid 999999 is not running) go at the next run into those names; another name's and a
# live writer's stay.
mkdir p7
t_k=p7/$(tmpname k.png 999999 1000000 1) t_s=p7/$(tmpname s.2.png 999999 1000003 1)
t_o=p7/$(tmpname other.png 999999 1000001 1) t_live=p7/$(tmpname k.png $$ 1000002)
touch "$t_k" "$t_s" "$t_o" "$t_live"
expect_exit 0 "$EAWDIFF" --diff-image p7/k.png ref.exr noisy.exr && [ -s p7/k.png ] &&
    [ ! -e "$t_k" ] && [ -e "$t_o" ] && [ -e "$t_live" ] &&
    ok "stale picture temporary removed, others kept" ||
    fail "stale temporaries: p7 has $(ls -A p7)"
expect_exit 0 "$EAWDIFF" --montage p7/s.png ref.exr noisy.exr noisy.exr && [ -s p7/s.2.png ] &&
    [ ! -e "$t_s" ] && ok "numbered picture's stale temporary removed" ||
    fail "numbered stale temporary: p7 has $(ls -A p7)"
ls -a p7 | grep -q 'tmp[0-9]' && fail "a temporary of the old naming (.NAME.tmpPID.png) was left"
finish
