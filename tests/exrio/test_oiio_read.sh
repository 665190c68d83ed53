#!/bin/sh
# test_oiio_read.sh: files written by OpenImageIO (Blender 3.x/4.x and generic names, half, float,
# uint, every compression, tiled and mip-mapped, multi-part, offset data windows) decode to
# exactly what OIIO itself decodes; partial decodes of half RGB (the OpenEXRCore 3.1.5 crash);
# deep and multi-view files are refused.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/exrio/lib_exrio.sh"

$GEN gen files || { echo "FAIL: generator"; exit 1; }
n=0
for exr in files/*.exr; do
    base=${exr%.exr}
    [ -f "$base.txt" ] || continue
    if "$EXRCMP" check "$exr" "$base.txt" "$base.ref"; then n=$((n+1)); else fail "$exr"; fi
done
[ "$n" -ge 17 ] || fail "only $n files compared"
"$EXRCMP" subsets files/rgb_half_zip.exr || fail "half RGB partial decode"
"$EXRCMP" subsets files/tiled_zip.exr || fail "tiled partial decode"

# part names as OIIO wrote them
names=$("$EXRCMP" names files/multipart.exr | tr '\n' ' ')
[ "$names" = "beauty normal ids " ] || fail "part names: $names"

# corrupt DWA data goes through the C++ fallback: 4 = EAW_ERR_FORMAT, a reason without the name
head -c 3000 files/generic_dwaa.exr >dwa_cut.exr
"$EXRCMP" refuse dwa_cut.exr 4 "corrupt or truncated DWA data" || fail "truncated DWA"
head -c 2000 files/tiled_zip.exr >tiled_cut.exr
"$EXRCMP" refuse tiled_cut.exr 4 "corrupt or truncated" || fail "truncated tiles"

# refusals: 5 = EAW_ERR_UNSUPPORTED
"$EXRCMP" refuse files/multiview.exr 5 "multi-view" || fail "multi-view not refused"
if command -v oiiotool >/dev/null 2>&1 &&
    oiiotool files/generic_zip.exr --deepen -o deep.exr >/dev/null 2>&1; then
    "$EXRCMP" refuse deep.exr 5 "deep" || fail "deep not refused"
else
    echo "note: oiiotool --deepen unavailable, deep refusal not checked here"
fi
finish
