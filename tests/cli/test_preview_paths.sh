# test_preview_paths.sh: --preview may replace neither an input (the colour or an AOV file, by
# name, normalised name or link) nor the output: a usage error (exit 2) of one line before any
# work, the inputs byte-identical, nothing written. The same run with another preview works.
. "$ROOT/tests/lib.sh"
unset OCIO
$PY "$ROOT/tests/cli/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
"$EAWDENOISE" generic.exr -o victim.png -q && "$EAWDENOISE" normal.exr -o nv.png -q ||
    { echo "cannot make the PNG inputs"; exit 1; }
ln -s victim.png link.png
for f in generic.exr victim.png nv.png; do cp "$f" "$f.orig"; done
mkdir o

# refused MESSAGE args...: exit 2 with exactly MESSAGE, inputs unchanged, o/ and . hold nothing new.
refused() {
    _want=$1; shift
    if expect_exit 2 "$EAWDENOISE" "$@"; then
        [ "$OUT" = "$_want" ] || fail "wanted exactly '$_want', got '$OUT'"
    fi
    for _f in generic.exr victim.png nv.png; do
        cmp -s "$_f" "$_f.orig" || fail "$_f changed: $*"
    done
    [ -L link.png ] || fail "link.png replaced: $*"
    [ -z "$(ls -A o)" ] || fail "a refused run wrote $(ls -A o): $*"
    ls -a | grep -q eawtmp && fail "temporary left: $*"
    return 0
}

refused "eawdenoise: victim.png: preview would overwrite the input; choose another --preview" \
    victim.png -o o/v.exr --preview victim.png
refused "eawdenoise: ./o/../victim.png: preview would overwrite the input; choose another --preview" \
    victim.png -o o/v.exr --preview ./o/../victim.png
refused "eawdenoise: link.png: preview would overwrite the input; choose another --preview" \
    victim.png -o o/v.exr --preview link.png
refused "eawdenoise: nv.png: preview would overwrite the normal input; choose another --preview" \
    generic.exr --normal-file nv.png -o o/q.exr --preview nv.png
refused "eawdenoise: o/same.png: preview would overwrite the output; choose another --preview" \
    generic.exr -o o/same.png --preview o/same.png
refused "eawdenoise: o/../o/same.png: preview would overwrite the output; choose another --preview" \
    generic.exr -o o/same.png --preview o/../o/same.png
# The output's own check comes first, and still speaks of -o.
refused "eawdenoise: victim.png: output would overwrite the input; choose another -o" \
    victim.png -o victim.png --preview victim.png

# The same runs with a preview of their own: both files written.
expect_exit 0 "$EAWDENOISE" generic.exr --normal-file nv.png -o o/q.exr --preview o/q.png &&
    [ -s o/q.exr ] && [ -s o/q.png ] && ok "a preview beside the output" ||
    fail "preview beside the output: $OUT"
expect_exit 0 "$EAWDENOISE" victim.png -o o/v.exr --preview o/v.png && [ -s o/v.png ] ||
    fail "preview of a PNG input: $OUT"
for f in generic.exr victim.png nv.png; do cmp -s "$f" "$f.orig" || fail "$f changed"; done
finish
