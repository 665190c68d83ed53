#!/bin/sh
# tests/demo.sh: make demo: trace a scene, denoise it, print the error before and after.
set -eu
BUILD=${1:-build}
DIR=demo
mkdir -p "$DIR"
if [ -x "$BUILD/eawtrace" ]; then
    echo "== tracing the Cornell box: 4 spp input and a 256 spp reference (eawtrace)"
    "$BUILD/eawtrace" --scene box --spp 4 --size 256x256 --seed 1 -o "$DIR/box_4spp.exr"
    "$BUILD/eawtrace" --scene box --spp 256 --size 256x256 --seed 2 -o "$DIR/box_ref.exr"
    IN=$DIR/box_4spp.exr REF=$DIR/box_ref.exr
else
    echo "== no eawtrace: using the Blender 3.4 Cycles frames in tests/data"
    IN=tests/data/blender34_4spp.exr REF=tests/data/blender34_ref.exr
fi
echo "== channels and mapping (eawdenoise --list)"
"$BUILD/eawdenoise" --list "$IN" | sed -n '/^mapping/,$p'
echo "== denoising (eawdenoise -v: auto mode, albedo demodulation, variance-guided weights)"
"$BUILD/eawdenoise" "$IN" -o "$DIR/denoised_auto.exr" -v
echo "== denoising with --mode literal (the seed's filter at its default sigmas)"
"$BUILD/eawdenoise" "$IN" -o "$DIR/denoised.exr" --mode literal
if [ -x "$BUILD/eawdiff" ]; then
    echo "== error against the reference: input, literal, auto (default)"
    "$BUILD/eawdiff" "$REF" "$IN" "$DIR/denoised.exr" "$DIR/denoised_auto.exr"
else
    echo "== (eawdiff not built: no error figures)"
fi
echo "== outputs in $DIR/"
