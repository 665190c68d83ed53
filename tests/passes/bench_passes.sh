#!/bin/sh
# tests/passes/bench_passes.sh: relMSE and time of --passes against the Combined-only path, in
# literal and auto mode, on the Blender fixture and the tracer scenes (make testdata).
# Usage: sh tests/passes/bench_passes.sh [BUILD] [SPP...]   (default build, 4); prints a table.
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}; [ $# -gt 0 ] && shift
SPPS=${*:-4}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
PY=/usr/bin/python3
rel() { "$BUILD/eawdiff" --json --no-ssim --no-flip "$1" "$2" |
    $PY -c 'import json,sys; print("%.4g" % json.load(sys.stdin)["tests"][0]["relmse"])'; }
secs() { $PY -c 'import json,sys; j=json.load(open(sys.argv[1])); print("%.3f" % j["seconds"]["filter"])' "$1"; }
printf '%-22s %-8s %10s %10s %10s %8s %8s %8s %s\n' input mode "in relMSE" normal passes ratio \
    "t norm" "t pass" "passes skipped"
run() { # name noisy ref
    r_in=$(rel "$3" "$2")
    for m in literal auto; do
        "$BUILD/eawdenoise" "$2" -o "$T/n.exr" --mode $m --json >"$T/n.json" || return
        "$BUILD/eawdenoise" "$2" -o "$T/p.exr" --mode $m --passes --json >"$T/p.json" || return
        rn=$(rel "$3" "$T/n.exr"); rp=$(rel "$3" "$T/p.exr")
        sk=$($PY -c 'import json,sys; print(",".join(x["name"] for x in json.load(open(sys.argv[1]))["passes"]["light"] if x["status"] == "skipped-empty") or "-")' "$T/p.json")
        printf '%-22s %-8s %10s %10s %10s %8.3f %8s %8s %s\n' "$1" $m "$r_in" "$rn" "$rp" \
            "$($PY -c "print($rp / $rn)")" "$(secs "$T/n.json")" "$(secs "$T/p.json")" "$sk"
    done
}
run blender34_4spp "$ROOT/tests/data/blender34_4spp.exr" "$ROOT/tests/data/blender34_ref.exr"
for spp in $SPPS; do
    for s in box atrium shadows sky glossy; do
        f=$ROOT/testdata/${s}_${spp}spp.exr
        [ -f "$f" ] && run "${s}_${spp}spp" "$f" "$ROOT/testdata/${s}_ref.exr"
    done
done
