#!/bin/sh
# test_picture_names.sh: --diff-image and --montage must be NAME.png and may not be an input (by
# name, another spelling, a symlink, a hard link, or a numbered name of a sequence) or each other:
# each is refused with exit 2 and one line before any work, the inputs stay byte-identical and no
# picture is written.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1
mkdir keep pics && cp ref.exr noisy.exr keep/

# Inputs under picture-like names: eawdiff reads an EXR by its magic number, whatever its name.
reset() {
    rm -f in.png t.2.png link.exr hard.png alias
    cp keep/ref.exr ref.exr && cp keep/noisy.exr noisy.exr
    cp keep/ref.exr in.png       # the reference, named .png
    cp keep/noisy.exr t.2.png    # a test image named as the second picture of a sequence
    ln -s in.png link.exr        # the reference through a symlink: a picture in.png replaces it
    ln in.png hard.png           # the reference under a second (hard) link
    ln -s pics alias             # a second spelling of the directory pics
}
unchanged() {
    cmp -s ref.exr keep/ref.exr && cmp -s noisy.exr keep/noisy.exr && cmp -s in.png keep/ref.exr &&
        cmp -s link.exr keep/ref.exr && cmp -s hard.png keep/ref.exr && cmp -s t.2.png keep/noisy.exr
}
# refused LABEL MESSAGE "PICTURES" ARGS...: exit 2, OUT is exactly MESSAGE (so one line), every
# input as it was, none of PICTURES written.
refused() {
    label=$1 msg=$2 pics=$3
    shift 3
    reset
    expect_exit 2 "$EAWDIFF" "$@" || return
    [ "$OUT" = "$msg" ] || { fail "$label: said '$OUT', wanted '$msg'"; return; }
    unchanged || { fail "$label: an input changed"; return; }
    for p in $pics; do
        [ ! -e "$p" ] || { fail "$label: $p was written"; return; }
    done
    ok "$label"
}
H="; see 'eawdiff --help'"

refused "--diff-image naming the reference (.exr)" \
    "eawdiff: --diff-image: 'ref.exr' is not NAME.png (pictures are PNG files)$H" "" \
    --diff-image ref.exr ref.exr noisy.exr
refused "--montage naming the test image (.exr)" \
    "eawdiff: --montage: 'noisy.exr' is not NAME.png (pictures are PNG files)$H" "" \
    --montage noisy.exr ref.exr noisy.exr
refused "--diff-image not .png" \
    "eawdiff: --diff-image: 'err.tif' is not NAME.png (pictures are PNG files)$H" "err.tif" \
    --diff-image err.tif ref.exr noisy.exr
refused "--montage with no name before .png" \
    "eawdiff: --montage: 'pics/.png' is not NAME.png (pictures are PNG files)$H" "pics/.png" \
    --montage pics/.png ref.exr noisy.exr
refused "--diff-image the reference by name" \
    "eawdiff: --diff-image: 'in.png' would overwrite the reference 'in.png'$H" "" \
    --diff-image in.png in.png noisy.exr
refused "--diff-image the reference as ./NAME" \
    "eawdiff: --diff-image: './in.png' would overwrite the reference 'in.png'$H" "" \
    --diff-image ./in.png in.png noisy.exr
refused "--diff-image the target of the reference's symlink" \
    "eawdiff: --diff-image: 'in.png' would overwrite the reference 'link.exr'$H" "" \
    --diff-image in.png link.exr noisy.exr
refused "--montage a hard link of the reference" \
    "eawdiff: --montage: 'hard.png' would overwrite the reference 'in.png'$H" "" \
    --montage hard.png in.png noisy.exr
refused "--montage the test image" \
    "eawdiff: --montage: 'in.png' would overwrite the test image 'in.png'$H" "" \
    --montage in.png ref.exr in.png
refused "numbered --diff-image (t.2.png) the second test" \
    "eawdiff: --diff-image t.png: 't.2.png' would overwrite the test image 't.2.png'$H" \
    "t.png t.1.png t.3.png" --diff-image t.png ref.exr noisy.exr t.2.png
refused "numbered --montage (t.2.png) the third test" \
    "eawdiff: --montage t.png: 't.2.png' would overwrite the test image 't.2.png'$H" \
    "t.png t.1.png t.3.png" --montage t.png ref.exr noisy.exr noisy.exr t.2.png
refused "--diff-image and --montage the same name" \
    "eawdiff: --diff-image 'p.png' and --montage 'p.png' are the same file; give each its own$H" \
    "p.png" --diff-image p.png --montage p.png ref.exr noisy.exr
refused "--diff-image and --montage spelt apart (./)" \
    "eawdiff: --diff-image 'P.PNG' and --montage './P.PNG' are the same file; give each its own$H" \
    "P.PNG" --diff-image P.PNG --montage ./P.PNG ref.exr noisy.exr
refused "--diff-image and --montage through a directory symlink" \
    "eawdiff: --diff-image 'pics/q.png' and --montage 'alias/q.png' are the same file; give each its own$H" \
    "pics/q.png" --diff-image pics/q.png --montage alias/q.png ref.exr noisy.exr

# What is allowed still works: any case of .png, two distinct names, numbered names of a sequence.
reset
expect_exit 0 "$EAWDIFF" --diff-image OK.PNG --montage pics/m.png ref.exr noisy.exr &&
    [ -s OK.PNG ] && [ -s pics/m.png ] && unchanged && ok "OK.PNG and pics/m.png written" ||
    fail "allowed pictures"
expect_exit 0 "$EAWDIFF" --diff-image pics/s.png ref.exr noisy.exr in.png &&
    [ -s pics/s.1.png ] && [ -s pics/s.2.png ] && unchanged && ok "numbered pictures written" ||
    fail "numbered pictures"
finish
