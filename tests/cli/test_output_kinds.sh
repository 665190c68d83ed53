#!/bin/sh
# test_output_kinds.sh: an output or preview that is a symbolic link is written through the link
# (the link stays, its target gets the file, also when it does not exist yet); a FIFO or a
# directory in the output's place is refused before the input is read (exit 1, left as it was).
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/cli/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
mkdir store
ln -s store/real.exr link.exr
ln -s store/new.exr dangling.exr
ln -s store/pv.png pv.png
expect_exit 0 "$EAWDENOISE" generic.exr -o link.exr -q
[ -L link.exr ] && [ -f store/real.exr ] && ok "symlinked output written through the link" ||
    fail "symlinked output: $(ls -l link.exr store)"
expect_exit 0 "$EAWDENOISE" generic.exr -o dangling.exr --preview pv.png -q
[ -L dangling.exr ] && [ -f store/new.exr ] && [ -L pv.png ] && [ -f store/pv.png ] &&
    ok "dangling links: their targets created" || fail "dangling links: $(ls -l . store)"
cmp -s store/real.exr store/new.exr && ok "same output either way" || fail "outputs differ"
ls -a store | grep -q eawtmp && fail "temporary left in store/"
mkfifo fifo.exr
mkdir dir.exr
expect_exit 1 "$EAWDENOISE" generic.exr -o fifo.exr &&
    expect_msg "eawdenoise: fifo.exr: is not a regular file (a FIFO); outputs are replaced by rename, so give a file name"
[ -p fifo.exr ] || fail "the FIFO was replaced"
expect_exit 1 "$EAWDENOISE" generic.exr -o dir.exr && expect_msg "dir.exr: is not a regular file (a directory)"
expect_exit 1 "$EAWDENOISE" generic.exr -o ok.exr --preview fifo.exr && expect_msg "fifo.exr: is not a regular file (a FIFO)"
[ -e ok.exr ] && fail "output written although the preview is refused"
finish
