# test_dir_sync.sh: every atomic write (EXR, PFM, OpenImageIO's TIFF and PNG, a preview) syncs
# its file before the rename and the target's directory after it, so that a power cut leaves the
# old file or the whole new one under the name (eawdenoise(1), FILES). Read off strace: after
# the rename into the target, an open of its directory and an fsync of that descriptor.
. "$ROOT/tests/lib.sh"
command -v strace >/dev/null || skip "no strace (make deps-test installs it)"
strace -f -o /dev/null true 2>/dev/null || skip "strace cannot trace here (ptrace refused)"
IN="$ROOT/testdata/box_4spp.exr"
[ -f "$IN" ] || skip "no $IN (make testdata)"
mkdir out

# synced TARGET cmd...: runs cmd under strace; TARGET renamed into place, then its directory
# opened and that descriptor fsync'd, the file's own fsync before the rename.
synced() {
    _t=$1; shift
    rm -f trace
    strace -f -qq -o trace -e trace=openat,fsync,rename "$@" 2>err || {
        fail "$_t: $* failed: $(cat err)"; return 1; }
    $PY - "$_t" trace <<'EOF' || { fail "$_t: $(cat why)"; return 1; }
import re, sys
target, lines = sys.argv[1], open(sys.argv[2]).read().splitlines()
d = target.rsplit("/", 1)[0] if "/" in target else "."
why = open("why", "w")
ren = [i for i, l in enumerate(lines) if re.search(r'rename\("[^"]*", "%s"\)\s*= 0' % re.escape(target), l)]
if not ren:
    why.write("no rename into the target"); sys.exit(1)
r = ren[-1]
tmp = re.search(r'rename\("([^"]*)"', lines[r]).group(1)
fd = [re.search(r"=\s*(\d+)$", l).group(1) for l in lines[:r] if '"%s"' % tmp in l and "openat" in l]
if not fd or not any(re.search(r"fsync\(%s\)\s*= 0" % f, l) for l in lines[:r] for f in fd):
    why.write("the temporary %s is not fsync'd before its rename" % tmp); sys.exit(1)
for i in range(r + 1, len(lines)):
    m = re.search(r'openat\(AT_FDCWD, "%s/?", [^)]*O_DIRECTORY[^)]*\)\s*= (\d+)' % re.escape(d), lines[i])
    if m and any(re.search(r"fsync\(%s\)\s*= 0" % m.group(1), l) for l in lines[i + 1:]):
        sys.exit(0)
why.write("its directory %s is not opened and fsync'd after the rename" % d); sys.exit(1)
EOF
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
