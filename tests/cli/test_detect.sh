# test_detect.sh: AOV detection on every naming scheme (files written by OpenImageIO).
. "$ROOT/tests/lib.sh"
# The inputs are uniform noise in every channel, albedo included: auto mode would not
# demodulate by such an albedo (it does not explain the colour; tests/auto/test_albedo_guard.sh),
# and the filtering checks here are of the detection, so they run the literal filter.
$PY "$ROOT/tests/cli/mkdetect.py" . || { echo "cannot make inputs"; exit 1; }

expect_exit 0 "$EAWDENOISE" --list blender4.exr
expect_msg "  color     ViewLayer.Combined.R, ViewLayer.Combined.G, ViewLayer.Combined.B"
expect_msg "  normal    ViewLayer.Normal.X, ViewLayer.Normal.Y, ViewLayer.Normal.Z  [world space]"
expect_msg "  position  ViewLayer.Position.X, ViewLayer.Position.Y, ViewLayer.Position.Z"
expect_msg "  albedo    ViewLayer.Diffuse Color.R, ViewLayer.Diffuse Color.G, ViewLayer.Diffuse Color.B"
expect_msg "  depth     ViewLayer.Depth.Z"
expect_msg "  alpha     ViewLayer.Combined.A"
expect_msg "ViewLayer.Diffuse Indirect.R"
expect_msg "  passes    DiffDir, DiffInd, GlossInd; DiffCol, GlossCol (absent)  [--passes would fail: a Col is absent]"
expect_exit 0 "$EAWDENOISE" --mode literal blender4.exr -o b4.exr
$PY "$ROOT/tests/cli/check_output.py" blender4.exr b4.exr "ViewLayer.Combined." || fail "blender4 output"

expect_exit 0 "$EAWDENOISE" --list noisy.exr
expect_msg "  color     ViewLayer.Noisy Image.R, ViewLayer.Noisy Image.G, ViewLayer.Noisy Image.B"
expect_msg "  normal    ViewLayer.Denoising Normal.X, ViewLayer.Denoising Normal.Y, ViewLayer.Denoising Normal.Z  [camera space]"
expect_msg "  albedo    ViewLayer.Denoising Albedo.R"
expect_msg "  depth     ViewLayer.Denoising Depth.Z  [background 0]"
expect_msg "  alpha     (absent)"
expect_exit 0 "$EAWDENOISE" --list noisy.exr --color Combined
expect_msg "  color     ViewLayer.Combined.R, ViewLayer.Combined.G, ViewLayer.Combined.B"
expect_msg "  alpha     ViewLayer.Combined.A"
expect_exit 0 "$EAWDENOISE" --list noisy.exr --color ViewLayer.Combined
expect_msg "  color     ViewLayer.Combined.R"
expect_exit 0 "$EAWDENOISE" --mode literal noisy.exr -o noisy_out.exr
$PY "$ROOT/tests/cli/check_output.py" noisy.exr noisy_out.exr "ViewLayer.Noisy Image." || fail "noisy output"

expect_exit 0 "$EAWDENOISE" --list generic_lower.exr
expect_msg "  color     R, G, B"
expect_msg "  normal    normal.X, normal.Y, normal.Z"
expect_msg "  position  position.X, position.Y, position.Z"
expect_msg "  albedo    albedo.R, albedo.G, albedo.B"
expect_msg "  depth     Z"
expect_msg "  alpha     A"
expect_msg "  passes    (no light passes: --passes needs DiffDir ... VolumeInd)"
expect_exit 0 "$EAWDENOISE" --mode literal generic_lower.exr -o gl.exr
$PY "$ROOT/tests/cli/check_output.py" generic_lower.exr gl.exr "" || fail "generic output"

expect_exit 0 "$EAWDENOISE" --list multipart.exr
expect_msg '2 parts'
expect_msg '  color     Combined.R, Combined.G, Combined.B'
expect_msg '  normal    Normal.X, Normal.Y, Normal.Z'
expect_msg '  position  Position.X, Position.Y, Position.Z'
expect_exit 0 "$EAWDENOISE" multipart.exr -o mp.exr
[ "$($PY -c 'import OpenImageIO as o; print(o.ImageInput.open("mp.exr").spec(1).getattribute("name"))')" = aux ] ||
    fail "multipart output lost its second part"
finish
