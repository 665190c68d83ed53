#!/bin/sh
# test_povray.sh: a real POV-Ray 3.7 EXR (half R,G,B, 300x300, zip: the layout that crashes
# OpenEXRCore 3.1.5 on partial decodes) decodes like OIIO decodes it, with 1 or 2 channels asked
# for too, and survives a copy through our writer with its header attributes.
. "$ROOT/tests/lib.sh"
need povray
. "$ROOT/tests/exrio/lib_exrio.sh"

cat > scene.pov <<'POV'
camera { location <0, 1, -3> look_at <0, 0.5, 0> }
light_source { <2, 4, -3> color rgb 1 }
sphere { <0, 0.5, 0>, 0.5 pigment { color rgb <0.9, 0.3, 0.2> } }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.2 } }
POV
povray +W300 +H300 +FE +Opov.exr scene.pov -D +Q4 -GA >povray.log 2>&1 ||
    { tail -5 povray.log; skip "povray could not render"; }
[ -f pov.exr ] || skip "povray wrote no EXR"
$GEN dump pov.exr || fail "OIIO dump"
"$EXRCMP" check pov.exr pov.txt pov.ref || fail "decode differs from OIIO"
"$EXRCMP" subsets pov.exr || fail "partial decodes"
"$EXRCMP" copy pov.exr copy.exr 4 || fail "copy"
$GEN verify pov.exr,copy.exr || fail "copy differs"
finish
