#!/bin/sh
# bench.sh: runs the bench program over the tracer scenes, then plots time against relMSE with
# each method's Pareto front. usage: bench.sh BUILD TESTDATA OUTDIR (BENCH_QUICK=1: a smoke run)
set -eu
BUILD=$1 TESTDATA=$2 OUT=$3
quick=${BENCH_QUICK:-0}
[ -f "$TESTDATA/box_4spp.exr" ] || { echo "bench: no $TESTDATA/box_4spp.exr: run make testdata" >&2; exit 2; }
mkdir -p "$OUT"
"$BUILD/bench" "$TESTDATA" "$BUILD/eawdenoise" "$OUT" "$quick"
csv=$OUT/results.csv
# The plot's data files live in a scratch directory, removed on exit.
dat=$(mktemp -d "${TMPDIR:-/tmp}/eawbench.XXXXXX")
trap 'rm -rf "$dat"' EXIT
# Pareto front per method: by increasing time, the points that lower the best relMSE so far.
for m in eaw auto auto_levels_auto atrous_plain gaussian literal unfiltered oidn; do
    awk -F, -v m="$m" 'NR > 1 && $2 == m && $10 != "" && $10 != "nan" {
        t = ($7 == "" ? 0 : $7); if (t <= 0) t = 0.001; print t, $10 }' "$csv" |
        sort -g | awk 'BEGIN { b = 1e300 } $2 < b { b = $2; print }' >"$dat/front_$m.dat"
    awk -F, -v m="$m" 'NR > 1 && $2 == m && $10 != "" && $10 != "nan" {
        t = ($7 == "" ? 0 : $7); if (t <= 0) t = 0.001; print t, $10 }' "$csv" >"$dat/all_$m.dat"
done
# The front over every method and input: what the best choice costs at each time budget.
cat "$dat"/all_*.dat | sort -g | awk 'BEGIN { b = 1e300 } $2 < b { b = $2; print }' >"$dat/front_all.dat"
if command -v gnuplot >/dev/null 2>&1; then
    plot="'$dat/front_all.dat' with steps lc rgb 'black' dt 2 lw 1 title 'Pareto front, all'"
    i=0
    for m in eaw auto auto_levels_auto literal atrous_plain gaussian unfiltered oidn; do
        i=$((i + 1))
        [ -s "$dat/all_$m.dat" ] || continue
        plot="$plot, '$dat/all_$m.dat' with points lc $i pt 7 ps 0.6 title '$m', '$dat/front_$m.dat' with lines lc $i lw 2 notitle"
    done
    gnuplot <<GP
set terminal pngcairo size 1000,700 noenhanced
set output '$OUT/time_vs_error.png'
set logscale xy
set xlabel 'filter time per frame (ms; unfiltered plotted at 0.001)'
set ylabel 'relMSE against the reference'
set title 'eawdenoise bench: all scenes and spp; lines = Pareto front per method'
set key outside right
plot $plot
GP
    echo "bench: wrote $csv and $OUT/time_vs_error.png"
else
    echo "bench: wrote $csv (gnuplot not found: no plot)"
fi
