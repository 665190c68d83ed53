#!/bin/sh
# test_zip_level.sh: --zip-level changes the output's size (9 smaller than 1), never its pixels (OIIO),
# on the libdeflate path and on OpenEXRCore's zlib path (EAW_NO_LIBDEFLATE=1); out-of-range
# levels are usage errors.
. "$ROOT/tests/lib.sh"
in=$ROOT/tests/data/blender34_4spp.exr
for lib in 0 1; do
    for lv in 1 9; do
        EAW_NO_LIBDEFLATE=$lib "$EAWDENOISE" "$in" -o "l${lib}_$lv.exr" --zip-level $lv -q ||
            fail "--zip-level $lv (EAW_NO_LIBDEFLATE=$lib)"
    done
done
"$PY" - l0_1.exr l0_9.exr l1_1.exr l1_9.exr <<'PY' || fail "pixels or sizes"
import os, sys
import numpy as np, OpenImageIO as oiio
imgs = []
for f in sys.argv[1:]:
    i = oiio.ImageInput.open(f)
    assert i, f
    assert i.spec().get_string_attribute("compression") == "zip", f
    imgs.append(i.read_image(oiio.FLOAT))
    i.close()
for f, a in zip(sys.argv[2:], imgs[1:]):
    assert np.array_equal(a, imgs[0], equal_nan=True), f + " differs from " + sys.argv[1]
sz = [os.path.getsize(f) for f in sys.argv[1:]]
print("sizes (zlib 1, zlib 9, libdeflate 1, libdeflate 9):", sz)
assert sz[1] < sz[0] and sz[3] < sz[2], "level 9 not smaller than level 1: the level is not applied"
PY
expect_exit 2 "$EAWDENOISE" "$in" -o bad.exr --zip-level 0
expect_exit 2 "$EAWDENOISE" "$in" -o bad.exr --zip-level 10
[ -f bad.exr ] && fail "a refused level wrote a file"
finish
