#!/bin/sh
# montage.sh: at 1 spp, where the seed fails, the input, literal mode at its oracle-best sigmas
# and auto mode at its defaults, side by side with their error maps (eawdiff --montage), and the
# relMSE of each. Usage: montage.sh BUILD TESTDATA OUTDIR [SPP]
# Writes OUTDIR/montage_<spp>spp.png (one row per scene: reference | test | error, for input,
# literal and auto; the error maps of a scene on one scale, 0 to 0.5) and
# OUTDIR/montage_<spp>spp.txt (the figures).
set -eu
B=$1 T=$2 OUT=$3 SPP=${4:-1}
SCENES=${MONTAGE_SCENES:-"box atrium shadows sky glossy"}
PY=/usr/bin/python3
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT INT TERM
relmse() { # REF TEST: relMSE of TEST's colour
    "$B/eawdiff" --json --no-ssim --no-flip "$1" "$2" |
        $PY -c 'import json,sys; print(json.load(sys.stdin)["tests"][0]["relmse"])'
}
: > "$W/fig.txt"
printf '%-8s %10s %10s %10s %8s  %s\n' scene input literal auto auto/lit "literal's best sigmas" \
    >> "$W/fig.txt"
rows=""
for s in $SCENES; do
    in=$T/${s}_${SPP}spp.exr ref=$T/${s}_ref.exr
    [ -f "$in" ] && [ -f "$ref" ] || { echo "montage: $in or $ref missing (make testdata)" >&2; exit 1; }
    # Literal's oracle: the bench_auto grid (sigma_c x sigma_n x sigma_p at 5 levels).
    best=inf bestarg=""
    for c in 0.15 0.5 1.5; do for n in 0.1 0.5; do for p in 0.1 0.5; do
        "$B/eawdenoise" --mode literal "$in" -o "$W/l.exr" -q --only-color \
            --sigma-color $c --sigma-normal $n --sigma-position $p
        r=$(relmse "$ref" "$W/l.exr")
        if $PY -c "import sys; sys.exit(0 if $r < float('$best') else 1)"; then
            best=$r bestarg="$c/$n/$p"
            cp "$W/l.exr" "$W/${s}_lit.exr"
        fi
    done; done; done
    "$B/eawdenoise" "$in" -o "$W/${s}_auto.exr" -q --only-color
    rin=$(relmse "$ref" "$in") ra=$(relmse "$ref" "$W/${s}_auto.exr")
    $PY -c "print('%-8s %10.4g %10.4g %10.4g %8.3f  %s' % ('$s', $rin, $best, $ra, $ra / $best, '$bestarg'))" \
        >> "$W/fig.txt"
    "$B/eawdiff" --diff-max 0.5 --montage "$W/${s}.png" "$ref" "$in" "$W/${s}_lit.exr" "$W/${s}_auto.exr" \
        >/dev/null
    rows="$rows $W/${s}.1.png $W/${s}.2.png $W/${s}.3.png"
done
n=$(echo $SCENES | wc -w)
# One row per scene, columns input / literal / auto (oiiotool fills the grid row by row).
oiiotool $rows --mosaic:pad=4 3x$n --resize 50% -o "$OUT/montage_${SPP}spp.png"
cp "$W/fig.txt" "$OUT/montage_${SPP}spp.txt"
cat "$W/fig.txt"
echo "montage: $OUT/montage_${SPP}spp.png (per scene: input, literal at its best sigmas, auto;" \
    "each reference | test | error)"
