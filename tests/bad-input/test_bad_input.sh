# test_bad_input.sh: broken, hostile and unsupported inputs, unwritable outputs, bad options:
# exact exit status, a one-line message naming the file and the problem, no output or temporary
# left, inputs untouched.
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/bad-input/mkcorpus.py" . || { echo "cannot make the corpus"; exit 1; }
for f in "$ROOT"/tests/bad-input/corpus/*.exr; do # committed regressions, if any
    [ -f "$f" ] && cp "$f" . && printf '%s\t%s\n' "$(basename "$f")" "eawdenoise: " >>cases.tsv
done
INPUTS=$(ls *.exr)
sum0=$(cat $INPUTS | md5sum)
ncase=0

# no_output OUT: neither OUT nor any temporary (eawtmp / .tmp) beside it.
no_output() {
    [ -e "$1" ] && fail "output $1 was left behind"
    ls -a "$(dirname "$1")" 2>/dev/null | grep -q 'eawtmp\|\.tmp' &&
        fail "temporary file left in $(dirname "$1"): $(ls -a "$(dirname "$1")")"
    return 0
}
# one_line: the last run printed exactly one line.
one_line() {
    [ "$(printf '%s\n' "$OUT" | wc -l)" -eq 1 ] || fail "not one line: $OUT"
}
# bad CODE FILE TEXT ARGS...: eawdenoise ARGS fails with CODE, one line "eawdenoise: FILE: ...TEXT".
bad() {
    code=$1 file=$2 text=$3; shift 3
    ncase=$((ncase + 1))
    expect_exit "$code" "$EAWDENOISE" "$@" && expect_msg "eawdenoise: $file: " &&
        expect_msg "$text" && one_line
}

# Every generated broken file: exit 1 (or 0 where the library recovers), out.exr never left.
while IFS="$(printf '\t')" read -r name expect; do
    if [ "$expect" = RECOVERED ]; then
        ncase=$((ncase + 1))
        expect_exit 0 "$EAWDENOISE" "$name" -o out.exr && ok "$name: recovered"
        rm -f out.exr
        continue
    fi
    bad 1 "$name" "$expect" "$name" -o out.exr && ok "$name: $(echo "$OUT" | cut -c1-100)"
    no_output out.exr
done <cases.tsv

# The 1e6 x 1e6 window is refused before allocation: little memory used (under ASan too).
/usr/bin/time -f '%M' -o rss.txt "$EAWDENOISE" huge_window.exr -o out.exr 2>/dev/null
rss=$(tail -n 1 rss.txt)
[ "$rss" -lt 400000 ] && ok "huge_window.exr refused at $rss KiB max RSS" ||
    fail "huge_window.exr: max RSS $rss KiB"
# DWA tiles far larger than the image: OpenEXR's C++ reader would allocate 572 MiB per tile
# buffer for this 850-byte 4x4 file (fuzz_exr, CI); refused before that.
cp "$ROOT/tests/fuzz/corpus/fuzz_exr/regress-imf-tile-size.exr" bigtile_dwa.exr
/usr/bin/time -f '%M' -o rss.txt "$EAWDENOISE" bigtile_dwa.exr -o out.exr 2>/dev/null
bad 1 bigtile_dwa.exr "corrupt header: DWA tiles of 572 MiB each for a 4x4 image" \
    bigtile_dwa.exr -o out.exr
no_output out.exr
rss=$(tail -n 1 rss.txt)
[ "$rss" -lt 400000 ] && ok "bigtile_dwa.exr refused at $rss KiB max RSS" ||
    fail "bigtile_dwa.exr: max RSS $rss KiB"
# A repeated dataWindow (4325377x2) that OpenEXRCore ignores (it read 8x8) and OpenEXR's C++
# reader takes: it allocated 830 MB for this 767-byte DWA file (fuzz_exr); refused.
cp "$ROOT/tests/fuzz/corpus/fuzz_exr/regress-imf-dup-attr.exr" dup_attr.exr
bad 1 dup_attr.exr "corrupt header: an attribute runs past the end of the file" \
    dup_attr.exr -o out.exr
no_output out.exr
# good.exr decodes to 48x40x9 floats = 67.5 KiB.
bad 1 good.exr "data window 48x40 needs 6.44e-05 GiB, above --max-memory 3.05e-05 GiB" \
    good.exr -o out.exr --max-memory 32K
no_output out.exr

# AOV files that do not match good.exr (48x40).
bad 1 aov_small.exr "size 47x40 differs from the colour image's 48x40" good.exr \
    --position-file aov_small.exr -o out.exr
bad 1 aov_tall.exr "size 48x41 differs" good.exr --normal-file aov_tall.exr -o out.exr
bad 1 deep.exr "deep data" good.exr --albedo-file deep.exr -o out.exr
bad 1 trunc_3_40.exr "corrupt or truncated header" good.exr --normal-file trunc_3_40.exr -o out.exr
no_output out.exr

# Output equal to the input through a hard link (same inode, other name).
ln good.exr hardlink.exr
bad 2 hardlink.exr "output would overwrite the input" good.exr -o hardlink.exr
rm -f hardlink.exr

# Unwritable outputs: missing directory, read-only file system, full disk.
bad 1 nodir/sub/out.exr "No such file or directory" good.exr -o nodir/sub/out.exr
mkdir -p ro full
if mount -t tmpfs -o ro,size=64k tmpfs ro 2>/dev/null; then
    bad 1 ro/out.exr "Read-only file system" good.exr -o ro/out.exr
    no_output ro/out.exr
    umount ro
else
    echo "skipped: cannot mount a read-only tmpfs (not root?)"
fi
# good.exr holds 48x40x9 random floats (~69 KB compressed): a 32 KiB file system cannot take it.
if mount -t tmpfs -o size=32k tmpfs full 2>/dev/null; then
    bad 1 full/out.exr "No space left on device" good.exr -o full/out.exr
    no_output full/out.exr
    [ -z "$(ls -A full)" ] || fail "full disk: left $(ls -A full)"
    umount full
else
    echo "tmpfs not mountable: simulating a full disk with ulimit -f"
fi
# ulimit -f in a subshell (SIGXFSZ ignored, so the write fails with EFBIG instead of a kill).
ncase=$((ncase + 1))
OUT=$( (trap '' XFSZ; ulimit -f 16; "$EAWDENOISE" good.exr -o big.exr) 2>&1); rc=$?
[ $rc -eq 1 ] || fail "ulimit -f: exit $rc: $OUT"
expect_msg "eawdenoise: big.exr: " && expect_msg "File too large" && one_line
no_output big.exr

# Bad option values.
for a in "--levels 0" "--levels -1" "--levels 1e3" "--levels ''" "--threads 0" \
    "--threads 99999" "--sigma-color ''" "--sigma-color 0x" "--sigma-normal -inf" \
    "--max-memory 0" "--max-memory -5G" "--max-memory 1Q" "--max-memory 5GiBs" \
    "--compression ''" "--isa sse9" "--mode auto2"; do
    ncase=$((ncase + 1))
    eval "expect_exit 2 \"\$EAWDENOISE\" good.exr -o out.exr $a" &&
        expect_msg "eawdenoise: ${a%% *}" && expect_msg "see 'eawdenoise --help'" && one_line
    no_output out.exr
done

# A fill spec with step 1 names no frame; it used to walk its whole range (2e9 steps: a fuzzing
# timeout, tests/fuzz/corpus/fuzz_cli/regress-frames-fill-step1).
ncase=$((ncase + 1))
expect_exit 2 /usr/bin/time -f '%U' -o cpu.txt timeout 60 "$EAWDENOISE" --frames 5-2147483647y1 \
    'f_####.exr' -o 'o_####.exr' &&
    expect_msg "eawdenoise: --frames: '5-2147483647y1' names no frame"
cpu=$(tail -n 1 cpu.txt)
awk -v t="$cpu" 'BEGIN { exit !(t < 1.5) }' || fail "--frames A-By1 took $cpu s of CPU"

[ "$(cat $INPUTS | md5sum)" = "$sum0" ] || fail "an input file changed"
echo "$ncase bad-input cases, $(wc -l <cases.tsv) corpus files"
finish
