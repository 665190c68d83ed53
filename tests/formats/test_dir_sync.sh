# test_dir_sync.sh: every atomic write (EXR, PFM, OpenImageIO's TIFF and PNG, a preview) syncs
# its file before the rename and the target's directory after it, so that a power cut leaves the
# old file or the whole new one under the name (eawdenoise(1), FILES). Read off strace: after
# the rename into the target, an open of its directory and an fsync of that descriptor.
. "$ROOT/tests/lib.sh"
command -v strace >/dev/null || skip "no strace (make deps-test installs it)"
strace -ff -o probe true 2>/dev/null || skip "strace cannot trace here (ptrace refused)"
IN="$ROOT/tests/data/blender34_4spp.exr"
[ -f "$IN" ] || { echo "no $IN"; exit 1; }
mkdir out
# LeakSanitizer stops a traced process (it needs ptrace itself): no leak check under strace here
# (every other test of the sanitizer run has it).
export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=0"

# synced TARGET cmd...: runs cmd under strace, a trace file per thread (-ff: no call split by
# another thread's), and checks it with dir_sync.py: the temporary fsync'd before its rename
# into TARGET, TARGET's directory opened and fsync'd after it, each fd from its open to its close.
synced() {
    _t=$1; shift
    rm -f trace.*
    strace -ff -qq -o trace -e trace=openat,open,fsync,close,rename,renameat,renameat2 "$@" \
        2>err || { fail "$_t: $* failed: $(cat err)"; return 1; }
    $PY "$ROOT/tests/formats/dir_sync.py" "$_t" trace.* || { fail "$_t: $(cat why)"; return 1; }
    ok "$_t: file synced, renamed, directory synced"
}

synced "$PWD/out/a.exr" "$EAWDENOISE" -q "$IN" -o "$PWD/out/a.exr"
synced "$PWD/out/a.pfm" "$EAWDENOISE" -q "$IN" -o "$PWD/out/a.pfm"
synced "$PWD/out/a.tif" "$EAWDENOISE" -q "$IN" -o "$PWD/out/a.tif"
synced "$PWD/out/p.png" "$EAWDENOISE" -q "$IN" -o "$PWD/out/b.exr" --preview "$PWD/out/p.png"
# A relative target in the current directory: its directory is "."
cd out && synced c.exr "$EAWDENOISE" -q "$IN" -o c.exr
cd ..
finish
