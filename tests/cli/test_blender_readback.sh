# test_blender_readback.sh: Blender itself reads eawdenoise's output of a Blender multilayer file
# as a multilayer image with the same passes as the input.
. "$ROOT/tests/lib.sh"
need blender
D=$ROOT/tests/data
expect_exit 0 "$EAWDENOISE" "$D/blender34_4spp.exr" -o out.exr
passes() {
    blender -b --factory-startup --python "$ROOT/tests/cli/blender_readback.py" -- "$1" 2>&1 |
        grep -E '^(TYPE|OUTPUTS)'
}
want=$(passes "$D/blender34_4spp.exr")
got=$(passes out.exr)
echo "input:  $want"
echo "output: $got"
case $want in *"TYPE MULTILAYER"*"OUTPUTS Combined|"*Position*) ;; *) fail "Blender did not read the input as multilayer" ;; esac
[ "$want" = "$got" ] || fail "Blender sees other passes in the output"
finish
