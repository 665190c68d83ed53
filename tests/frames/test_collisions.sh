# test_collisions.sh: before any frame runs, no frame's output or preview may replace an input of
# any frame (colour or AOV file, by normalised name or by device and inode), nor a preview another
# frame's output: a usage error (exit 2) naming both, every input byte-identical, nothing written.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
unset OCIO
mkseq src 10 || { echo "cannot make the input frames"; exit 1; }
# x/f_1.exr ... x/f_10.exr (%d: frame 1's f_10.exr is frame 10's name) and normals n/n_N.exr.
mkdir x n o keep
i=1
while [ $i -le 10 ]; do
    cp "src/in_$(printf %04d $i).exr" x/f_$i.exr
    cp x/f_$i.exr n/n_$i.exr
    i=$((i + 1))
done
ln -s ../x/f_2.exr o/l_1.exr
cp -r x n keep/
O_HAS="l_1.exr " # o/ holds only the links made here

# refused MESSAGE args...: exit 2 with exactly MESSAGE (no frame ran, so no other line), every
# input unchanged, and nothing new anywhere.
refused() {
    _want=$1; shift
    if expect_exit 2 "$EAWDENOISE" "$@"; then
        [ "$OUT" = "$_want; see 'eawdenoise --help'" ] ||
            fail "wanted exactly '$_want; see 'eawdenoise --help'', got '$OUT'"
    fi
    for _d in x n; do
        diff -r "$_d" "keep/$_d" >/dev/null || fail "$_d changed: $* :: $(diff -rq $_d keep/$_d)"
    done
    [ "$(ls -A o | tr '\n' ' ')" = "$O_HAS" ] && [ -L o/l_1.exr ] ||
        fail "a refused run wrote in o/: $(ls -A o | tr '\n' ' ')"
    no_temps x; no_temps n; no_temps o
    return 0
}

# Frame 1's output is frame 10's input, by name: in every shard, and with --frames leaving frame
# 10 out (its file is still one of the input sequence's).
refused "eawdenoise: frame 1's output 'x/f_10.exr' would overwrite frame 10's input 'x/f_10.exr'; choose another -o" \
    'x/f_%d.exr' -o 'x/f_%d0.exr'
refused "eawdenoise: frame 1's output 'x/f_10.exr' would overwrite frame 10's input 'x/f_10.exr'; choose another -o" \
    'x/f_%d.exr' -o 'x/f_%d0.exr' --shard 1/2 -q
refused "eawdenoise: frame 1's output 'x/f_10.exr' would overwrite frame 10's input 'x/f_10.exr'; choose another -o" \
    'x/f_%d.exr' -o 'x/f_%d0.exr' --frames 1-5
refused "eawdenoise: frame 1's output './x/../x/f_10.exr' would overwrite frame 10's input 'x/f_10.exr'; choose another -o" \
    'x/f_%d.exr' -o './x/../x/f_%d0.exr'
# AOV files: per frame, and one file for every frame.
refused "eawdenoise: frame 1's output 'n/n_10.exr' would overwrite frame 10's normal input 'n/n_10.exr'; choose another -o" \
    'x/f_%d.exr' --normal-file 'n/n_%d.exr' -o 'n/n_%d0.exr'
refused "eawdenoise: frame 3's output 'n/n_3.exr' would overwrite every frame's normal input 'n/n_3.exr'; choose another -o" \
    'x/f_%d.exr' --normal-file n/n_3.exr -o 'n/n_%d.exr'
# By device and inode: o/l_1.exr is a link to frame 2's input.
refused "eawdenoise: frame 1's output 'o/l_1.exr' would overwrite frame 2's input 'x/f_2.exr'; choose another -o" \
    'x/f_%d.exr' -o 'o/l_%d.exr'
# Previews: against inputs, and against another frame's output (a PNG output here).
refused "eawdenoise: frame 1's preview 'x/f_10.png' would overwrite frame 10's output 'x/f_10.png'; choose another --preview" \
    'x/f_%d.exr' -o 'x/f_%d.png' --preview 'x/f_%d0.png'
ln -s ../n/n_4.exr o/l_1.png
O_HAS="l_1.exr l_1.png "
refused "eawdenoise: frame 1's preview 'o/l_1.png' would overwrite frame 4's normal input 'n/n_4.exr'; choose another --preview" \
    'x/f_%d.exr' --normal-file 'n/n_%d.exr' -o 'o/d_%d.exr' --preview 'o/l_%d.png' --frames 1-4
rm o/l_1.png
O_HAS="l_1.exr "

# Patterns that are the input's, an AOV file's or the output's, once resolved: said as patterns.
refused "eawdenoise: output 'x/../x/f_%d.exr' would overwrite the input 'x/f_%d.exr'; choose another -o" \
    'x/f_%d.exr' -o 'x/../x/f_%d.exr'
refused "eawdenoise: preview 'x/f_%d.exr' would overwrite the input 'x/f_%d.exr'; choose another --preview" \
    'x/f_%d.exr' -o 'o/d_%d.exr' --preview 'x/f_%d.exr'
refused "eawdenoise: output 'n/n_%d.exr' would overwrite the normal input 'n/n_%d.exr'; choose another -o" \
    'x/f_%d.exr' --normal-file 'n/n_%d.exr' -o 'n/n_%d.exr'
refused "eawdenoise: preview './n/n_%d.exr' would overwrite the normal input 'n/n_%d.exr'; choose another --preview" \
    'x/f_%d.exr' --normal-file 'n/n_%d.exr' -o 'o/d_%d.exr' --preview './n/n_%d.exr'
refused "eawdenoise: preview 'o/./d_%d.png' would overwrite the output 'o/d_%d.png'; choose another --preview" \
    'x/f_%d.exr' -o 'o/d_%d.png' --preview 'o/./d_%d.png'
# A preview that is no picture fails once, before any frame, not frame by frame.
refused "eawdenoise: o/p_%d.exr: a preview is a .png, .jpg or .jpeg picture" \
    'x/f_%d.exr' -o 'o/d_%d.exr' --preview 'o/p_%d.exr'

# What is not a collision still runs: outputs and previews beside the inputs' names.
expect_exit 0 "$EAWDENOISE" 'x/f_%d.exr' --normal-file 'n/n_%d.exr' -o 'o/d_%d.exr' \
    --preview 'o/p_%d.png' --frames 1-2 && expect_msg "2 frames: 2 done" &&
    [ -s o/d_1.exr ] && [ -s o/d_2.exr ] && [ -s o/p_1.png ] && [ -s o/p_2.png ] ||
    fail "a run without collisions: $OUT"
expect_exit 0 "$EAWDENOISE" 'x/f_%d.exr' -o 'x/f_%d_dn.exr' --frames 9-10 ||
    fail "outputs beside the inputs: $OUT"
rm -f x/f_9_dn.exr x/f_10_dn.exr
diff -r x keep/x >/dev/null && diff -r n keep/n >/dev/null || fail "an input changed"
finish
