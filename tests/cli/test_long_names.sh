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

# key NAME [MAX]: the target's part of its temporaries' names, as imageio_tmp.c makes it (MAX
# 228: as earlier versions did).
key() {
    $PY - "$1" "${2:-199}" <<'PY'
import sys
b, m = sys.argv[1].encode(), int(sys.argv[2])
if len(b) <= m:
    print(b.decode())
else:
    h = 14695981039346656037
    for c in b:
        h = ((h ^ c) * 1099511628211) % (1 << 64)
    print(b[:m - 17].decode() + "~%016x" % h)
PY
}
k=$(key "$L.exr")
[ ${#k} -eq 199 ] || fail "key length ${#k}"
# A killed run's leftover of that long name goes at the next run into it (pid 999999 is not
# running); one of another long name with the same first 182 bytes stays. So does an earlier
# version's leftover (its key cut at 228 bytes, no host in its name: it cannot be checked)
# until it is a day old.
t3=$(tmpname "$k" 999999 3 1) t4=$(tmpname "$(key "${L}x.exr")" 999999 4 1)
t5=".$(key "$L.exr" 228).eawtmp-999999-5" t6=".$(key "$L.exr" 228).eawtmp-999999-6"
touch "$t3" "$t4" "$t5" "$t6"
touch -d '2 days ago' "$t6"
expect_exit 0 "$EAWDENOISE" color.exr -o "$L.exr" &&
    expect_msg "removed the temporary of a run that was killed" && [ ! -e "$t3" ] &&
    [ -e "$t4" ] && [ -e "$t5" ] && [ ! -e "$t6" ] && ok "long name's stale temporary removed" ||
    fail "long name's stale temporary: $(ls -A | grep eawtmp | cut -c200-)"
rm -f "$t4" "$t5"
# The same in a sequence (its outputs matched frame by frame for such names).
cp color.exr f_0001.exr && cp color.exr f_0002.exr
mkdir seq
t5="seq/$(tmpname "$(key "${L}_0002.exr")" 999999 5 1)"
touch "$t5"
expect_exit 0 "$EAWDENOISE" 'f_####.exr' -o "seq/${L}_####.exr" &&
    [ -s "seq/${L}_0001.exr" ] && [ -s "seq/${L}_0002.exr" ] && [ ! -e "$t5" ] &&
    ok "sequence: long names written, stale temporary removed" ||
    fail "sequence with long names: $(ls -A seq | cut -c1-40)"
ls -a | grep -q eawtmp && fail "a temporary was left"
finish
