# test_blender.sh: genuine Blender 3.4 Cycles multilayer EXRs are denoised with no channel flags,
# and the output keeps every other pass bit for bit (checked by OpenImageIO).
. "$ROOT/tests/lib.sh"
D=$ROOT/tests/data
for f in blender34_4spp blender34_4spp_half; do
    cp "$D/$f.exr" in.exr
    sum=$(md5sum < in.exr)
    expect_exit 0 "$EAWDENOISE" in.exr -o "$f.out.exr" || continue
    $PY "$ROOT/tests/cli/check_output.py" in.exr "$f.out.exr" "ViewLayer.Combined." || fail "$f output"
    [ "$(md5sum < in.exr)" = "$sum" ] || fail "$f: input changed"
    iinfo "$f.out.exr" >/dev/null 2>&1 || fail "$f: iinfo cannot read the output"
    oiiotool "$f.out.exr" --ch "ViewLayer.Combined.R,ViewLayer.Combined.G,ViewLayer.Combined.B" \
        -o combined.exr >/dev/null 2>&1 || fail "$f: oiiotool cannot extract Combined"
done

# The mapping of a Blender file, as --list prints it.
expect_exit 0 "$EAWDENOISE" --list "$D/blender34_4spp.exr"
expect_msg "  color     ViewLayer.Combined.R, ViewLayer.Combined.G, ViewLayer.Combined.B"
expect_msg "  normal    ViewLayer.Normal.X, ViewLayer.Normal.Y, ViewLayer.Normal.Z  [world space]"
expect_msg "  position  ViewLayer.Position.X, ViewLayer.Position.Y, ViewLayer.Position.Z"
expect_msg "  albedo    ViewLayer.Denoising Albedo.R, ViewLayer.Denoising Albedo.G, ViewLayer.Denoising Albedo.B"
expect_msg "  depth     ViewLayer.Depth.Z"
expect_msg "  alpha     ViewLayer.Combined.A"
expect_msg "mapping (layer \"ViewLayer\"):"
expect_msg "  passes    DiffDir, DiffInd, GlossDir, GlossInd; DiffCol, GlossCol  [for --passes]"
[ -e "$D/blender34_4spp.exr.out" ] && fail "--list wrote something"

# Overrides win: camera-space Denoising Normal instead of the world Normal.
expect_exit 0 "$EAWDENOISE" --list "$D/blender34_4spp.exr" --normal "Denoising Normal"
expect_msg "  normal    ViewLayer.Denoising Normal.X, ViewLayer.Denoising Normal.Y, ViewLayer.Denoising Normal.Z  [camera space]"
expect_exit 1 "$EAWDENOISE" --list "$D/blender34_4spp.exr" --normal "Nope"
expect_msg "no normal channels 'Nope'"

# --only-color and --half.
expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o only.exr --only-color --half
$PY "$ROOT/tests/cli/check_output.py" "$D/blender34_4spp.exr" only.exr "ViewLayer.Combined." \
    --only-color --half || fail "--only-color --half output"

# --json parses and reports the mapping, parameters and stage times.
expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o j.exr --json -l 3 --mode literal --sigma-color 0.5
printf '%s' "$OUT" > report.json
$PY - <<'PY' || fail "--json report"
import json
r = json.load(open("report.json"))
assert r["width"] == 64 and r["height"] == 40, r
assert r["mapping"]["color"]["channels"] == ["ViewLayer.Combined.R", "ViewLayer.Combined.G", "ViewLayer.Combined.B"]
assert r["mapping"]["normal"]["space"] == "world"
assert r["params"]["levels"] == 3 and abs(r["params"]["sigma_color"] - 0.5) < 1e-6, r["params"]
assert r["params"]["mode"] == "literal"
for k in ("read", "filter", "write", "total"):
    assert r["seconds"][k] >= 0
assert r["seconds"]["total"] >= r["seconds"]["filter"]
print("json ok")
PY
# Auto is the CLI's default mode; the auto-only and literal-only options are refused in the
# other mode, with the message naming the option.
expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o jd.exr --json
printf '%s' "$OUT" | $PY -c 'import json,sys; r=json.load(sys.stdin); assert r["params"]["mode"] == "auto", r["params"]' ||
    fail "the default mode is not auto"
for o in "--sigma-normal=0.2 --sigma-normal" "--sigma-position=2 --sigma-position" \
    "--sigma-colour=1 --sigma-color"; do
    expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o bad.exr ${o% *} &&
        expect_msg "eawdenoise: ${o#* } is a literal-mode option: add --mode literal (auto"
    expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o bad.exr --mode auto ${o% *} &&
        expect_msg "eawdenoise: ${o#* } is a literal-mode option: it needs --mode literal;"
done
for o in "--levels=auto --levels auto" "--sigma-luminance=3 --sigma-luminance" \
    "--auto-sigma-normal=1 --auto-sigma-normal" "--position-scale=2 --position-scale" \
    "--variance-estimator=mad --variance-estimator"; do
    expect_exit 2 "$EAWDENOISE" "$D/blender34_4spp.exr" -o bad.exr --mode literal ${o%% *} &&
        expect_msg "eawdenoise: ${o#* } is an auto-mode option: it does nothing with --mode literal"
done
[ -e bad.exr ] && fail "a usage error left bad.exr"
finish
