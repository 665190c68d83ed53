# test_layers.sh: view layers with a dot in their name, a part per view layer, UINT channels
# where an AOV or the colour would be (inputs from mklayers.py, written by OpenImageIO).
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/cli/mklayers.py" . || { echo "cannot make inputs"; exit 1; }

# mapping FILE ARGS...: the "mapping" block of --list (to the passes line), as text.
mapping() { f=$1; shift; "$EAWDENOISE" --list "$@" "$f" 2>&1 | sed -n '/^mapping/,/^  passes/p'; }
# json_map FILE ARGS...: layer and mapping of a --json run (auto mode, which reads depth and
# variance too), one line per kind, sorted keys.
json_map() {
    f=$1; shift
    "$EAWDENOISE" --json "$@" "$f" -o "jm_$f" 2>/dev/null | $PY -c '
import json, sys
d = json.load(sys.stdin)
print("layer", d["layer"])
for k, v in d["mapping"].items():
    print(k, json.dumps(v, sort_keys=True))'
}
full() { # the mapping of every AOV of layer $1, channels named with prefix $2
    L=$1 P=$2
    printf '%s\n' "mapping (layer \"$L\"):" \
        "  color     ${P}Combined.R, ${P}Combined.G, ${P}Combined.B" \
        "  normal    ${P}Normal.X, ${P}Normal.Y, ${P}Normal.Z  [world space]" \
        "  position  ${P}Position.X, ${P}Position.Y, ${P}Position.Z" \
        "  albedo    ${P}Denoising Albedo.R, ${P}Denoising Albedo.G, ${P}Denoising Albedo.B" \
        "  depth     ${P}Depth.Z" "  variance  ${P}Variance.V" "  alpha     ${P}Combined.A" \
        "  passes    (no light passes: --passes needs DiffDir ... VolumeInd)"
}

# Blender's second view layer, ViewLayer.001: the layer is all before Pass.Chan, dots and all.
layer001=$(full ViewLayer.001 ViewLayer.001.)
[ "$(mapping dot_layer.exr)" = "$layer001" ] || fail "dot_layer: $(mapping dot_layer.exr)"
expect_exit 1 "$EAWDENOISE" --list two_layers.exr
expect_msg "2 view layers with colour (ViewLayer.001, ViewLayer); pick one with --layer NAME"
[ "$(mapping two_layers.exr --layer ViewLayer.001)" = "$layer001" ] ||
    fail "--layer ViewLayer.001: $(mapping two_layers.exr --layer ViewLayer.001)"
[ "$(mapping two_layers.exr --layer ViewLayer)" = "$(full ViewLayer ViewLayer.)" ] ||
    fail "--layer ViewLayer: $(mapping two_layers.exr --layer ViewLayer)"
# --color LAYER.PASS alone picks that layer's AOVs too (they were dropped).
[ "$(mapping two_layers.exr --color ViewLayer.001.Combined)" = "$layer001" ] ||
    fail "--color ViewLayer.001.Combined: $(mapping two_layers.exr --color ViewLayer.001.Combined)"
# The run maps what --list shows, exactly, whichever of the two says the layer.
a=$(json_map two_layers.exr --layer ViewLayer.001)
b=$(json_map two_layers.exr --color ViewLayer.001.Combined)
c=$(json_map dot_layer.exr)
[ "$(echo "$a" | head -n 1)" = "layer ViewLayer.001" ] || fail "--json layer: $a"
for k in color normal position albedo depth variance alpha; do
    echo "$a" | grep -q "^$k .*\"ViewLayer.001\.[A-Z]" || fail "--json $k not of ViewLayer.001: $a"
done
[ "$a" = "$(echo "$c" | sed 's/dot_layer/two_layers/')" ] || fail "--json --layer: $a :: $c"
[ "$a" = "$b" ] || fail "--json --color differs from --layer: $a :: $b"
expect_exit 1 "$EAWDENOISE" --list two_layers.exr --layer ViewLayer.002
expect_msg "no view layer 'ViewLayer.002' with colour; layers with colour: ViewLayer.001, ViewLayer"

# A part per view layer, its channels unprefixed: the part's name is the layer.
expect_exit 1 "$EAWDENOISE" --list part_layers.exr
expect_msg "2 view layers with colour (ViewLayer, Other); pick one with --layer NAME"
expect_exit 0 "$EAWDENOISE" --list part_layers.exr --layer ViewLayer
expect_msg '  color     Combined.R, Combined.G, Combined.B  [part 0]'
expect_msg '  normal    Normal.X, Normal.Y, Normal.Z  [world space]  [part 0]'
expect_msg '  variance  Variance.V  [part 0]'
expect_exit 0 "$EAWDENOISE" --list part_layers.exr --layer Other
expect_msg '  color     Combined.R, Combined.G, Combined.B  [part 1]'
expect_msg '  normal    (absent)' # ViewLayer's normal is not Other's
expect_msg '  alpha     Combined.A  [part 1]'
expect_exit 0 "$EAWDENOISE" --list part_layers.exr --color Other.Combined
expect_msg 'mapping (layer "Other")'
expect_msg '  color     Combined.R, Combined.G, Combined.B  [part 1]'
# Each layer's colour is what is denoised; the other part is kept bit for bit.
for L in ViewLayer Other; do
    expect_exit 0 "$EAWDENOISE" --mode literal --layer "$L" part_layers.exr -o "pl_$L.exr"
done
expect_exit 0 "$EAWDENOISE" --layer ViewLayer part_layers.exr -o pl_auto.exr # Emit, unprefixed
$PY - <<'PY' || fail "part per layer: wrong part denoised"
import numpy as np, OpenImageIO as oiio
def px(path, part):
    b = oiio.ImageBuf(path, part, 0)
    return np.array(b.get_pixels(oiio.FLOAT)), list(b.spec().channelnames)
for denoised, kept, out in ((0, 1, "pl_ViewLayer.exr"), (1, 0, "pl_Other.exr")):
    a, names = px("part_layers.exr", denoised)
    o, _ = px(out, denoised)
    rgb = [names.index(f"Combined.{c}") for c in "RGB"]
    assert not np.array_equal(a[..., rgb], o[..., rgb]), f"{out}: part {denoised} unchanged"
    rest = [i for i in range(len(names)) if i not in rgb]
    assert np.array_equal(a[..., rest], o[..., rest]), f"{out}: part {denoised} AOVs changed"
    assert np.array_equal(px("part_layers.exr", kept)[0], px(out, kept)[0]), f"{out}: part {kept} changed"
PY
# Two layer parts and an aux part of neither's: the aux part's AOVs serve the chosen layer.
expect_exit 1 "$EAWDENOISE" --list part_layers_aux.exr
expect_msg "2 view layers with colour (Front, Back)"
expect_exit 0 "$EAWDENOISE" --list part_layers_aux.exr --layer Back
expect_msg '  color     Combined.R, Combined.G, Combined.B  [part 1]'
expect_msg '  normal    Normal.X, Normal.Y, Normal.Z  [world space]  [part 2]'
# A part per pass of bare channels is no view layer: the first part's R,G,B is the colour
# (as before), --color PART picks another, a part named after an AOV gives it.
expect_exit 0 "$EAWDENOISE" --list part_passes.exr
expect_msg 'mapping:'
expect_msg '  color     R, G, B  [part 0]'
expect_msg '  normal    X, Y, Z  [world space]  [part 2]'
expect_exit 0 "$EAWDENOISE" --list part_passes.exr --color diffuse
expect_msg '  color     R, G, B  [part 1]'

# UINT channels where an AOV would be: left out with a warning, alike in --list and the run.
expect_exit 0 "$EAWDENOISE" --list uint_normal.exr
expect_msg '  normal    (left out: N.X, N.Y, N.Z are of type uint)'
expect_exit 0 "$EAWDENOISE" --mode literal uint_normal.exr -o un.exr
expect_msg "warning: uint_normal.exr: normal channels N.X, N.Y, N.Z are of type uint: left out"
[ "$(json_map uint_normal.exr | grep '^normal')" = "normal null" ] || fail "uint normal mapped"
expect_exit 0 "$EAWDENOISE" -q --mode literal uint_normal.exr -o un_q.exr
[ -z "$OUT" ] || fail "-q still warns: $OUT"
expect_exit 1 "$EAWDENOISE" --list uint_normal.exr --normal N
expect_msg "normal channels 'N' (N.X, N.Y, N.Z) are of type uint; the AOV must be half or float"
# UINT colour stays an error, and says colour.
expect_exit 1 "$EAWDENOISE" --mode literal uint_color.exr -o uc.exr
expect_msg "the colour channels (R, G, B) are of type uint; the colour must be half or float"
case $OUT in *AOV*) fail "uint colour message speaks of an AOV: $OUT" ;; esac
finish
