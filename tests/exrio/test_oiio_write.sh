#!/bin/sh
# test_oiio_write.sh: files eaw writes, read back by OpenImageIO and iinfo: parts, channels and
# their types, windows, copied header attributes and values exact; scanline output from tiled
# input; long channel names; --half narrowing.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/exrio/lib_exrio.sh"

$GEN gen files || { echo "FAIL: generator"; exit 1; }
# exr_compression_t: 0 none, 2 zips, 3 zip, 4 piz
pairs=""
copy_then() { # in out compression [half]: copy now, verify all at once below (one Python start)
    "$EXRCMP" copy "files/$1" "$2" "$3" ${4:-} || fail "copy $1"
    pairs="$pairs files/$1,$2${4:+,$4}"
}
copy_then blender3_zip.exr b3.exr 3
copy_then blender3_zip.exr b3_half.exr 4 half
copy_then blender4_piz.exr b4.exr 0
copy_then multipart.exr mp.exr 3
copy_then tiled_zip.exr tiled.exr 2
copy_then tiled_mip_piz.exr mip.exr 3
copy_then generic_pxr24.exr pxr24.exr 4
copy_then generic_dwab.exr dwab.exr 3
# shellcheck disable=SC2086
$GEN verify $pairs || fail "OIIO sees differences"

names=$("$EXRCMP" names mp.exr | tr '\n' ' ')
[ "$names" = "beauty normal ids " ] || fail "part names after copy: $names"

if command -v iinfo >/dev/null 2>&1; then
    info=$(iinfo -v b3.exr 2>&1) || fail "iinfo cannot read b3.exr: $info"
    for want in "67 x   45" "ViewLayer.Combined.R (half)" "ViewLayer.Depth.Z (float)" \
        'compression: "zip"' "chromaticities: 0.64, 0.33" "worldToCamera: -1, -0.75, -0.5" "cycles.ViewLayer.samples: \"64\"" \
        "PixelAspectRatio: 1.25" "full/display size: 80 x 50" "pixel data origin: x=5, y=3"; do
        case $info in *"$want"*) ;; *) fail "iinfo -v b3.exr lacks '$want'" ;; esac
    done
    info=$(iinfo -v b4.exr 2>&1) || fail "iinfo cannot read b4.exr"
    case $info in *"ViewLayer.Transmission Indirect.R"*) ;; *) fail "long name lost" ;; esac
    case $(iinfo -v tiled.exr 2>&1) in *"tile size"*) fail "tiled.exr is tiled" ;; esac
else
    echo "note: iinfo not installed"
fi
finish
