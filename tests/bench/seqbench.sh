#!/bin/sh
# seqbench.sh: sequence throughput (frames/s) against the sum of single-frame end-to-end runs.
#   sh tests/bench/seqbench.sh BUILD [FRAMES [WxH [OPTIONS]]]      (make bench-seq)
# OPTIONS go to every eawdenoise run (e.g. --only-color, --compression piz); SEQ_INPUT=DIR takes
# the frames DIR/f_0001.exr ... from there instead of making them.
# Frames come from eawtrace (--frames, 1 spp: noisy and cheap to make), or, without the tracer,
# from the Blender fixture scaled up with oiiotool. Reports, per method, seconds and frames/s:
#   single     one `eawdenoise IN -o OUT` process per frame, wall times summed
#   serial     one sequence run, --pipeline-depth 1 (read, filter, write one after the other)
#   pipelined  one sequence run, default depth 3 (read, filter and write of 3 frames overlap)
#   filter     the filter stage alone (sum of per-frame filter seconds of the serial run)
# and checks that all methods wrote byte-identical files.
set -eu
BUILD=${1:-build}
N=${2:-8}
SIZE=${3:-1920x1080}
OPTS=${4:-}
E=$BUILD/eawdenoise
T=$BUILD/eawtrace
PY=/usr/bin/python3
W=$(mktemp -d "${TMPDIR:-/tmp}/eawseqbench.XXXXXX")
trap 'rm -rf "$W"' EXIT
mkdir "$W/in" "$W/single" "$W/serial" "$W/pipe"
now() { date +%s.%N; }
since() { echo "$(now) $1" | awk '{printf "%.3f", $1 - $2}'; }

t0=$(now)
if [ -n "${SEQ_INPUT:-}" ]; then
    src="$SEQ_INPUT"
    for f in "$SEQ_INPUT"/f_*.exr; do ln -s "$(cd "$(dirname "$f")" && pwd)/$(basename "$f")" "$W/in/"; done
    N=$(ls "$W/in" | wc -l)
elif [ -x "$T" ] && "$T" --scene box --spp 1 --size "$SIZE" --frames "$N" -q -o "$W/in/f.exr" 2>/dev/null; then
    src="eawtrace box, 1 spp"
else
    src="Blender 3.4 fixture scaled with oiiotool"
    oiiotool "$(dirname "$0")/../data/blender34_4spp.exr" --resize "$SIZE" -o "$W/in/base.exr"
    i=1
    while [ $i -le "$N" ]; do
        cp "$W/in/base.exr" "$W/in/f_$(printf %04d $i).exr"
        i=$((i + 1))
    done
    rm "$W/in/base.exr"
fi
echo "seqbench: $N frames of $SIZE ($src; ready in $(since "$t0") s), options '$OPTS', $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
mb=$(du -smL "$W/in" | cut -f1)
echo "seqbench: input $mb MB"

t0=$(now)
i=1
while [ $i -le "$N" ]; do
    f=$(printf %04d $i)
    "$E" "$W/in/f_$f.exr" -o "$W/single/f_$f.exr" -q $OPTS
    i=$((i + 1))
done
t_single=$(since "$t0")

t0=$(now)
"$E" "$W/in/f_####.exr" -o "$W/serial/f_####.exr" --pipeline-depth 1 --json -q $OPTS >"$W/serial.json"
t_serial=$(since "$t0")

t0=$(now)
"$E" "$W/in/f_####.exr" -o "$W/pipe/f_####.exr" --json -q $OPTS >"$W/pipe.json"
t_pipe=$(since "$t0")

for d in serial pipe; do
    for f in "$W/single"/*.exr; do
        cmp -s "$f" "$W/$d/$(basename "$f")" || { echo "seqbench: $d differs from single: $(basename "$f")"; exit 1; }
    done
done

$PY - "$N" "$t_single" "$t_serial" "$t_pipe" "$W/serial.json" "$W/pipe.json" <<'PY'
import json, sys
n = int(sys.argv[1]); ts, tr, tp = map(float, sys.argv[2:5])
def stages(path):
    fr = [json.loads(l) for l in open(path)]
    fr = [o["report"]["seconds"] for o in fr if o.get("status") == "done"]
    return {k: sum(s[k] for s in fr) for k in ("read", "filter", "write")}
s = stages(sys.argv[5]); p = stages(sys.argv[6])
print("seqbench: stage seconds summed over frames, serial run: read %.2f, filter %.2f, write %.2f"
      % (s["read"], s["filter"], s["write"]))
print("seqbench: the same inside the pipelined run (stages share the cores): read %.2f, filter %.2f, write %.2f"
      % (p["read"], p["filter"], p["write"]))
print("%-10s %9s %9s %8s" % ("method", "seconds", "frames/s", "vs single"))
for name, t in (("single", ts), ("serial", tr), ("pipelined", tp), ("filter", s["filter"])):
    print("%-10s %9.2f %9.3f %8.2fx" % (name, t, n / t, ts / t))
PY
echo "seqbench: outputs of all methods byte-identical; load at the end $(cut -d' ' -f1-3 /proc/loadavg)"
