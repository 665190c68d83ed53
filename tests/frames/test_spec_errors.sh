# test_spec_errors.sh: bad frame specs, patterns and sequence options are usage errors (exit 2)
# with a message that names the problem, and write nothing. (The grammar itself, with many more bad
# specs, is tested in tests/unit/test_frames.c; here each kind of error reaches the exit status.)
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
mkseq in 2 || { echo "cannot make the input frames"; exit 1; }
mkdir out

bad() { # message, args...
    _want=$1; shift
    expect_exit 2 "$EAWDENOISE" "$@" && expect_msg "$_want" && expect_msg "see 'eawdenoise --help'"
}
bad "--frames: '1-x' is not a frame spec: expected the last frame after '-' at 'x'" \
    'in/in_####.exr' -o 'out/o_####.exr' --frames 1-x
bad "--frames: '1-10x0' is not a frame spec: expected a non-zero step after 'x'" \
    'in/in_####.exr' -o 'out/o_####.exr' --frames 1-10x0
bad "--frames: '1-3x99999999999' is not a frame spec: a number beyond 2147483647 in magnitude at '99999999999'" \
    'in/in_####.exr' -o 'out/o_####.exr' --frames 1-3x99999999999
bad "--frames: '1-5z' is not a frame spec: unexpected character at 'z'" \
    'in/in_####.exr' -o 'out/o_####.exr' --frames 1-5z
bad "(forms: 7, 1-240, 1-240x2, 1-240:2, 1-240y2" 'in/in_####.exr' -o 'out/o_####.exr' --frames x
bad "names more than 1000000 frames" 'in/in_####.exr' -o 'out/o_####.exr' --frames 1-99999999
bad "--shard: '3/3' is not K/N with 0 <= K < N" 'in/in_####.exr' -o 'out/o_####.exr' --shard 3/3
bad "--shard-mode: 'stripes' is neither 'roundrobin' nor 'block'" \
    'in/in_####.exr' -o 'out/o_####.exr' --shard-mode stripes
bad "--missing: 'ignore' is neither 'error' nor 'skip'" \
    'in/in_####.exr' -o 'out/o_####.exr' --missing ignore
bad "--pipeline-depth: '0' is not a whole number from 1 to 8" \
    'in/in_####.exr' -o 'out/o_####.exr' --pipeline-depth 0
bad "the output 'out/o.exr' has no frame number, so every frame would overwrite it" \
    'in/in_####.exr' -o 'out/o.exr'
bad "--frames needs a frame number in the input name" in/in_0001.exr -o 'out/o_####.exr' --frames 1-2
bad "more than one frame number in 'in/in_##_##.exr' ('##' and '##'); use one" \
    'in/in_##_##.exr' -o 'out/o_####.exr' --frames 1
bad "would overwrite the input" 'in/in_####.exr' -o 'in/in_%04d.exr' --frames 1-2
bad "--shard needs a sequence" in/in_0001.exr -o out/o.exr --shard 0/2
bad "--list takes one file, not the sequence" --list 'in/in_####.exr'
expect_exit 2 env SLURM_ARRAY_TASK_ID=z "$EAWDENOISE" 'in/in_####.exr' -o 'out/o_####.exr' \
    --shard auto && expect_msg "--shard auto: SLURM_ARRAY_TASK_ID='z' is not a number"
[ -z "$(ls -A out)" ] || fail "usage errors wrote $(ls -A out)"

# Nothing to find is an input problem (exit 1), not a usage error.
expect_exit 1 "$EAWDENOISE" 'in/none_####.exr' -o 'out/o_####.exr' &&
    expect_msg "eawdenoise: in/none_####.exr: no files match; give the frames with --frames"
finish
