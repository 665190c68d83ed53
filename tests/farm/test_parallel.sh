# test_parallel.sh: the GNU parallel recipes of README.md and eawdenoise(1) FARMS, with local jobs
# (and with --sshlogin ':' , parallel's name for this machine, so the remote form runs too): every
# frame done once, byte-identical to denoising each frame alone.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
need parallel
N=8
mkseq shot $N || { echo "cannot make the input frames"; exit 1; }
refs shot $N ref || { echo "cannot denoise single frames"; exit 1; }
PATH=$BUILD:$PATH
export PATH

# Recipe 1: one shard per job, each job a pipelined sequence run.
mkdir den
parallel --will-cite -j 4 eawdenoise 'shot/in_####.exr' -o 'den/in_####.exr' --frames 1-$N \
    --shard {}/4 -j 1 --skip-existing -q ::: 0 1 2 3 || fail "recipe 1 failed"
same_as_refs den/in_ ref $(seq 1 $N)
no_temps den

# Recipe 2: one frame per job (frames from a list; a rerun skips the finished ones).
rm -rf den; mkdir den
seq 1 $N | parallel --will-cite -j 3 eawdenoise 'shot/in_####.exr' -o 'den/in_####.exr' \
    --frames {} -j 1 --skip-existing -q || fail "recipe 2 failed"
same_as_refs den/in_ ref $(seq 1 $N)
out=$(seq 1 $N | parallel --will-cite -j 3 eawdenoise 'shot/in_####.exr' -o 'den/in_####.exr' \
    --frames {} -j 1 --skip-existing 2>&1) || fail "recipe 2 rerun failed"
[ "$(echo "$out" | grep -c 'skipped, den/in_[0-9]*.exr exists')" -eq $N ] ||
    fail "rerun did not skip every frame: $out"

# Recipe 3: remote machines with --sshlogin and a shared directory; ':' is this machine.
rm -rf den; mkdir den
parallel --will-cite --sshlogin 2/: --workdir "$PWD" eawdenoise 'shot/in_####.exr' \
    -o 'den/in_####.exr' --frames 1-$N --shard {}/4 -j 1 --skip-existing -q ::: 0 1 2 3 ||
    fail "recipe 3 failed"
same_as_refs den/in_ ref $(seq 1 $N)
finish
