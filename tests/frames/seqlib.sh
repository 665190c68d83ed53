# tests/frames/seqlib.sh: shared by the sequence and farm tests (sourced after tests/lib.sh).
# mkseq DIR N [SIZE]: DIR/in_0001.exr ... DIR/in_000N.exr, distinct tiny frames: tracer frames
# (eawtrace --frames) when the tracer works, else variants of the Blender 3.4 fixture made by
# eawdenoise itself with a different level count per frame (so every frame differs).
mkseq() {
    _d=$1 _n=$2 _size=${3:-48x32}
    mkdir -p "$_d"
    if [ -x "$EAWTRACE" ] &&
        "$EAWTRACE" --scene box --spp 2 --size "$_size" --frames "$_n" -q -o "$_d/in.exr" \
            >/dev/null 2>&1 && [ -f "$_d/in_$(printf %04d "$_n").exr" ]; then
        SEQ_SOURCE=eawtrace
        return 0
    fi
    SEQ_SOURCE=blender-fixture
    _i=1
    while [ $_i -le "$_n" ]; do
        "$EAWDENOISE" "$ROOT/tests/data/blender34_4spp.exr" -o "$_d/in_$(printf %04d $_i).exr" \
            --levels $(( (_i - 1) % 6 + 1 )) --mode literal --sigma-color $_i -q || return 1
        _i=$((_i + 1))
    done
}

# refs DIR N OUTDIR [options]: denoise each frame alone into OUTDIR/ref_NNNN.exr.
refs() {
    _d=$1 _n=$2 _o=$3; shift 3
    mkdir -p "$_o"
    _i=1
    while [ $_i -le "$_n" ]; do
        _f=$(printf %04d $_i)
        "$EAWDENOISE" "$_d/in_$_f.exr" -o "$_o/ref_$_f.exr" -q "$@" || return 1
        _i=$((_i + 1))
    done
}

# same_as_refs OUTPATTERN_PREFIX REFDIR FRAMES...: each output byte-identical to its reference.
same_as_refs() {
    _p=$1 _r=$2; shift 2
    for _i in "$@"; do
        _f=$(printf %04d "$_i")
        cmp -s "${_p}$_f.exr" "$_r/ref_$_f.exr" || { fail "frame $_i differs from denoising it alone (${_p}$_f.exr)"; continue; }
    done
}

# no_temps DIR: no temporary of the atomic writer is left in DIR.
no_temps() {
    if ls -a "$1" | grep -q 'eawtmp'; then fail "temporaries left in $1: $(ls -a "$1" | grep eawtmp | tr '\n' ' ')"; fi
}

# mkbig FILE: a 960x540 traced frame, whose write takes long enough (a 20 MB multilayer EXR)
# for a test to catch its temporary on disk; exits 77 when the tracer does not work.
mkbig() {
    "$EAWTRACE" --scene box --spp 1 --size 960x540 -q -o "$1" >/dev/null 2>&1 && [ -s "$1" ] ||
        skip "needs eawtrace for a frame big enough to catch a write in flight"
}

# wait_temp DIR: waits (up to 60 s) until a temporary is in DIR; 1 if none came.
wait_temp() {
    _i=0
    until ls -a "$1" 2>/dev/null | grep -q eawtmp; do
        _i=$((_i + 1))
        [ $_i -lt 6000 ] || return 1
        sleep 0.01
    done
}

# dfl cmd... &: runs cmd as a background job with SIGINT, SIGQUIT and SIGHUP at their default
# actions (sh's background jobs ignore SIGINT and SIGQUIT, and the program keeps ignored signals
# ignored). It execs, so that $! is cmd's pid: for background jobs only.
dfl() {
    exec $PY -c 'import os, signal, sys
for s in (signal.SIGINT, signal.SIGQUIT, signal.SIGHUP, signal.SIGPIPE, signal.SIGXFSZ,
          signal.SIGXCPU):
    signal.signal(s, signal.SIG_DFL)
os.execv(sys.argv[1], sys.argv[1:])' "$@"
}
