# test_full_disk.sh: on a full disk every output format, preview and eawdiff picture fails as the
# man pages say (eawdenoise 1, eawdiff 2, one line naming the file and "No space left on device")
# and leaves neither the target nor a temporary. OpenImageIO's PNG writer renamed a truncated file
# into place with exit 0, and its JPEG writer's libjpeg ended the process (the temporary left).
# Needs a tmpfs mount (root): skipped otherwise.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
# 128x128 random colour: no format compresses it below 40 KB; literal mode with a tiny sigma
# leaves it as it is (the centre tap alone), so the outputs stay that large.
$PY -c "
import sys; sys.path.insert(0, '$ROOT/tests/formats'); import fmt, numpy as np
rng = np.random.default_rng(3)
fmt.write_oiio('in.exr', rng.uniform(0, 1, (128, 128, 3)).astype(np.float32))
fmt.write_oiio('in2.exr', rng.uniform(0, 1, (128, 128, 3)).astype(np.float32))" ||
    { echo "cannot make inputs"; exit 1; }
cp in.exr f_0001.exr && cp in2.exr f_0002.exr
D="--mode literal --sigma-color 1e-20"
mkdir full
mount -t tmpfs -o size=16k tmpfs full 2>/dev/null ||
    skip "cannot mount a tmpfs (mount needs root): full-disk test skipped"
trap 'umount full 2>/dev/null' EXIT INT TERM

# full_fails CODE FILE cmd...: exit CODE, one line naming FILE and the cause, full/ left empty.
full_fails() {
    _code=$1 _file=$2; shift 2
    expect_exit "$_code" "$@" &&
        expect_msg ": $_file: " && expect_msg "No space left on device" &&
        { [ "$(printf '%s\n' "$OUT" | wc -l)" -eq 1 ] || fail "more than one line: $OUT"; } &&
        ok "$_file: exit $_code, $OUT"
    [ -z "$(ls -A full)" ] || fail "$*: left $(ls -A full)"
    rm -rf full/* full/.[!.]* 2>/dev/null
    return 0
}

for ext in png jpg tif hdr pfm exr; do
    full_fails 1 full/o.$ext "$EAWDENOISE" in.exr $D -o full/o.$ext
done
full_fails 1 full/p.png "$EAWDENOISE" in.exr $D -o p.exr --preview full/p.png
full_fails 1 full/p.jpg "$EAWDENOISE" in.exr $D -o p2.exr --preview full/p.jpg
full_fails 2 full/m.png "$EAWDIFF" --montage full/m.png in.exr in2.exr
full_fails 2 full/d.png "$EAWDIFF" --diff-image full/d.png in.exr in2.exr
expect_exit 2 "$EAWDIFF" --montage full/m.png in.exr in2.exr
case $OUT in *"check the directory"*) fail "eawdiff's full-disk message points at the directory: $OUT" ;; esac
rm -rf full/* full/.[!.]* 2>/dev/null
# Every frame of a sequence fails on its own and the run goes on (libjpeg ended it at the first).
expect_exit 1 "$EAWDENOISE" 'f_####.exr' $D -o 'full/o_####.jpg' &&
    expect_msg "full/o_0001.jpg: cannot write: No space left on device" &&
    expect_msg "full/o_0002.jpg: cannot write: No space left on device" &&
    ok "a JPEG sequence on a full disk: both frames fail, the run goes on"
[ -z "$(ls -A full)" ] || fail "JPEG sequence: left $(ls -A full)"
# OpenImageIO writing the temporary itself (TIFF's way, above): the truncated PNG is found by
# reading it back (libpng says so on stderr too).
expect_exit 1 env EAW_OIIO_NO_IOPROXY=1 "$EAWDENOISE" in.exr $D -o full/o.png &&
    expect_msg "eawdenoise: full/o.png: cannot write: No space left on device (the file written does not read back whole: " &&
    ok "without the IOProxy: the truncated PNG is found by reading it back"
[ -z "$(ls -A full)" ] || fail "EAW_OIIO_NO_IOPROXY=1: left $(ls -A full)"

# The same runs where there is room: the failures above were the disk's.
for ext in png jpg tif hdr pfm exr; do
    expect_exit 0 "$EAWDENOISE" in.exr $D -o room.$ext && [ -s room.$ext ] &&
        [ "$(wc -c <room.$ext)" -gt 16384 ] || fail "room.$ext: $(ls -l room.$ext)"
done
expect_exit 0 env EAW_OIIO_NO_IOPROXY=1 "$EAWDENOISE" in.exr $D -o room2.png &&
    cmp -s room.png room2.png || fail "EAW_OIIO_NO_IOPROXY=1 writes another PNG"
expect_exit 0 "$EAWDENOISE" in.exr $D -o room.exr --preview room_p.png
expect_exit 0 "$EAWDENOISE" in.exr $D -o room.exr --preview room_p.jpg
expect_exit 1 "$EAWDIFF" --fail rmse=0.01 --montage room_m.png --diff-image room_d.png in.exr in2.exr
for f in room_p.png room_p.jpg room_m.png room_d.png; do
    [ -s $f ] && [ "$(wc -c <$f)" -gt 16384 ] || fail "$f: missing or too small to fill the disk"
done
ls -a | grep -q eawtmp && fail "a temporary was left"
finish
