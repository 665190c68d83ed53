#!/bin/sh
# test_bench_quick.sh: smoke run of `make bench` (BENCH_QUICK=1, no timing assertions): the CSV
# has every method, the filter and auto mode beat the unfiltered input, the literal path's error
# at the same setting equals the fast path's, and the end-to-end row has its split and memory.
. "$ROOT/tests/lib.sh"
td=$ROOT/testdata
if ! [ -f "$td/box_4spp.exr" ] || ! [ -f "$td/box_ref.exr" ]; then
    # No `make testdata` here (a clean CI clone): trace a small box and its reference instead.
    td=$TEST_TMP/td
    mkdir -p "$td"
    "$EAWTRACE" --scene box --spp 4 --size 96x96 --seed 1 -o "$td/box_4spp.exr" &&
        "$EAWTRACE" --scene box --spp 256 --size 96x96 --seed 2 -o "$td/box_ref.exr" ||
        { echo "eawtrace failed"; exit 1; }
fi
${CC:-cc} ${CFLAGS_T:-} -I"$ROOT/src" -o "$BUILD/bench" "$ROOT/tests/bench/bench.c" \
    "$BUILD/libeaw.a" ${LDLIBS_T:-} || { echo "bench does not build"; exit 1; }
BENCH_QUICK=1 sh "$ROOT/tests/bench/bench.sh" "$BUILD" "$td" out || fail "bench.sh failed"
csv=out/results.csv
for m in unfiltered eaw atrous_plain gaussian auto auto_levels_auto literal eawdenoise_default; do
    grep -q "^box_4spp,$m," "$csv" || fail "no $m row"
done
grep -q "^box_4spp,oidn_\(absent\|failed\)," "$csv" || grep -q "^box_4spp,oidn," "$csv" ||
    fail "no Open Image Denoise row"
"$PY" - "$csv" <<'PY' || fail "results"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
un = [float(r["relmse"]) for r in rows if r["method"] == "unfiltered"][0]
eaw = {(r["levels"], r["sigma_color"], r["sigma_normal"], r["sigma_position"]): float(r["relmse"])
       for r in rows if r["method"] == "eaw"}
lit = [r for r in rows if r["method"] == "literal"][0]
best = min(eaw.values())
same = eaw[(lit["levels"], lit["sigma_color"], lit["sigma_normal"], lit["sigma_position"])]
print(f"unfiltered relMSE {un:.4g}, best eaw {best:.4g}, literal {float(lit['relmse']):.4g}")
assert best < 0.5 * un, "the filter does not beat the noisy input"
assert abs(float(lit["relmse"]) - same) <= 1e-4 * same, "literal and fast errors differ"
auto = [float(r["relmse"]) for r in rows if r["method"].startswith("auto")]
assert auto and max(auto) < 0.5 * un, "auto mode does not beat the noisy input"
e2e = [r for r in rows if r["method"] == "eawdenoise_default"][0]
for k in ("end_to_end_ms", "read_ms", "write_ms", "peak_rss_mb"):
    assert float(e2e[k]) > 0, k + " missing from the end-to-end row"
PY
[ -s out/time_vs_error.png ] || ! command -v gnuplot >/dev/null || fail "no plot"
finish
