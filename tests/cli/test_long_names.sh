# test_long_names.sh: outputs whose names are close to the 255-byte limit. A temporary's name
# holds the target's, so it was longer than the output's and the write failed ("File name too
# long"); a name over EAW_TMP_KEY_MAX bytes now enters it as a key (imageio.h), for EXR, PFM and
# OpenImageIO outputs, eawdiff's pictures, and the leftovers of killed runs alike.
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/cli/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
cp color.exr ref.exr
L=$($PY -c 'print("n" * 240)')
for ext in exr pfm png; do
    expect_exit 0 "$EAWDENOISE" color.exr -o "$L.$ext" -q && [ -s "$L.$ext" ] &&
        ok "a 244-byte .$ext output" || fail "244-byte .$ext output"
done
expect_exit 0 "$EAWDIFF" --diff-image "p$L.png" ref.exr color.exr && [ -s "p$L.png" ] &&
    ok "a 245-byte picture" || fail "245-byte picture"
ls -a | grep -q eawtmp && fail "a temporary was left"

# key NAME: the target's part of its temporaries' names, as imageio_tmp.c makes it.
key() {
    $PY - "$1" <<'PY'
import sys
b = sys.argv[1].encode()
if len(b) <= 228:
    print(b.decode())
else:
    h = 14695981039346656037
    for c in b:
        h = ((h ^ c) * 1099511628211) % (1 << 64)
    print(b[:211].decode() + "~%016x" % h)
PY
}
k=$(key "$L.exr")
[ ${#k} -eq 228 ] || fail "key length ${#k}"
# A killed run's leftover of that long name goes at the next run into it (pid 999999 is not
# running); one of another long name with the same first 211 bytes stays.
touch ".$k.eawtmp-999999-3" ".$(key "${L}x.exr").eawtmp-999999-4"
expect_exit 0 "$EAWDENOISE" color.exr -o "$L.exr" &&
    expect_msg "removed the temporary of a run that was killed" && [ ! -e ".$k.eawtmp-999999-3" ] &&
    [ -e ".$(key "${L}x.exr").eawtmp-999999-4" ] && ok "long name's stale temporary removed" ||
    fail "long name's stale temporary"
# The same in a sequence (its outputs matched frame by frame for such names).
cp color.exr f_0001.exr && cp color.exr f_0002.exr
mkdir seq
k2=$(key "${L}_0002.exr")
touch "seq/.$k2.eawtmp-999999-5"
expect_exit 0 "$EAWDENOISE" 'f_####.exr' -o "seq/${L}_####.exr" &&
    [ -s "seq/${L}_0001.exr" ] && [ -s "seq/${L}_0002.exr" ] && [ ! -e "seq/.$k2.eawtmp-999999-5" ] &&
    ok "sequence: long names written, stale temporary removed" ||
    fail "sequence with long names: $(ls -A seq | cut -c1-40)"
finish
