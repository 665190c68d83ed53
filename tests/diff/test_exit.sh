#!/bin/sh
# test_exit.sh: eawdiff's exit status (0 within, 1 above, 2 trouble), its messages, JSON and CSV.
. "$ROOT/tests/lib.sh"
[ -x "$EAWDIFF" ] || skip "no $EAWDIFF"
$PY "$ROOT/tests/diff/mkpairs.py" . || exit 1

# RMSE of ref vs offset is 0.25 (a constant offset); PSNR 10 log10(1/0.0625) = 12.04 dB.
expect_exit 0 "$EAWDIFF" ref.exr offset.exr && ok "no threshold: 0"
expect_exit 0 "$EAWDIFF" --fail rmse=0.3 ref.exr offset.exr && ok "rmse within: 0"
expect_exit 1 "$EAWDIFF" --fail rmse=0.2 ref.exr offset.exr && expect_msg "rmse = 0.25 is above the threshold 0.2" && ok "rmse above: 1"
expect_exit 0 "$EAWDIFF" --fail psnr=12 ref.exr offset.exr && ok "psnr 12.04 >= 12: 0"
expect_exit 1 "$EAWDIFF" --fail PSNR=12.1 ref.exr offset.exr && expect_msg "is below the threshold 12.1" && ok "psnr below: 1"
expect_exit 1 "$EAWDIFF" --fail ssim=0.99 ref.exr noisy.exr && ok "ssim below: 1"
expect_exit 1 "$EAWDIFF" --fail rmse=1 --fail max=2 ref.exr noisy.exr && expect_msg "max = 2.976" && ok "max above (bad pixel 3.0): 1"
expect_exit 0 "$EAWDIFF" --fail nonfinite=0 ref.exr noisy.exr && ok "no non-finite: 0"
expect_exit 1 "$EAWDIFF" --fail nonfinite=0 ref.exr nan.exr && ok "non-finite pixels: 1"
expect_exit 0 "$EAWDIFF" --fail rmse=0.3 ref.exr offset.exr noisy.exr ref.exr && ok "sequence within: 0"
expect_exit 1 "$EAWDIFF" --fail rmse=0.1 ref.exr noisy.exr offset.exr && ok "one frame of a sequence above: 1"
# crop: a region without the bad pixel (17,9) has a much smaller max error
expect_exit 0 "$EAWDIFF" --fail max=0.5 --crop 20,0,28,40 ref.exr noisy.exr && ok "crop excludes the bad pixel: 0"
expect_exit 1 "$EAWDIFF" --fail max=0.5 --crop 10,5,10,10 ref.exr noisy.exr && ok "crop includes it: 1"

# trouble: 2, with "eawdiff: FILE: what; what to do"
expect_exit 2 "$EAWDIFF" ref.exr missing.exr && expect_msg "eawdiff: missing.exr: " && ok "missing file: 2"
expect_exit 2 "$EAWDIFF" ref.exr notexr.exr && expect_msg "eawdiff: notexr.exr: " && ok "not an EXR: 2"
expect_exit 2 "$EAWDIFF" ref.exr small.exr && expect_msg "size 24x20 differs from the reference's 48x40" && ok "sizes differ: 2"
expect_exit 2 "$EAWDIFF" ref.exr dw.exr && expect_msg "data window" && ok "data windows differ: 2"
expect_exit 2 "$EAWDIFF" --channels Q ref.exr noisy.exr && expect_msg "no channel or pass 'Q'" && expect_msg "the file has: B, G, R" && ok "channel missing: 2"
expect_exit 2 "$EAWDIFF" ref.exr gray.exr && expect_msg "eawdiff: gray.exr: " && ok "no colour in test: 2"
expect_exit 2 "$EAWDIFF" --crop 40,0,20,10 ref.exr noisy.exr && expect_msg "not inside the data window" && ok "crop outside: 2"
expect_exit 2 "$EAWDIFF" ref.exr && expect_msg "no test image" && ok "one file: 2"
expect_exit 2 "$EAWDIFF" --frobnicate ref.exr noisy.exr && expect_msg "unknown option" && ok "unknown option: 2"
expect_exit 2 "$EAWDIFF" --fail bogus=1 ref.exr noisy.exr && expect_msg "unknown metric" && ok "unknown metric: 2"
expect_exit 2 "$EAWDIFF" --fail rmse ref.exr noisy.exr && ok "--fail without =: 2"
expect_exit 2 "$EAWDIFF" --view Filmic ref.exr noisy.exr && expect_msg "need an OpenColorIO config" && ok "view without config: 2"
expect_exit 2 "$EAWDIFF" --ocio /nonexistent.ocio ref.exr noisy.exr && expect_msg "OpenColorIO" && ok "bad config: 2"
expect_exit 2 "$EAWDIFF" --montage /nonexistent-dir/m.png ref.exr noisy.exr && expect_msg "/nonexistent-dir/m.png" && ok "unwritable picture: 2"
expect_exit 2 "$EAWDIFF" --fail rmse=1 ref.exr noisy.exr small.exr && ok "trouble beats above: 2"

# --help on stdout with status 0, --version
"$EAWDIFF" --help >help.txt 2>err.txt && [ -s help.txt ] && [ ! -s err.txt ] && grep -q "Exit status" help.txt && ok "--help" || fail "--help"
"$EAWDIFF" --version | grep -q "^eawdiff [0-9]" && ok "--version" || fail "--version"

# JSON parses and carries what the table shows; NaN/Inf become null, identical images PSNR null
"$EAWDIFF" --json --fail rmse=0.1 ref.exr noisy.exr nan.exr ref.exr >out.json
[ $? -eq 0 ] || fail "json run exit"
$PY - <<'PYEOF' && ok "JSON parses, values sane" || fail "JSON"
import json
d = json.load(open("out.json"))
t = d["tests"]
assert [x["file"] for x in t] == ["noisy.exr", "nan.exr", "ref.exr"]
assert d["channels"] == ["R", "G", "B"] and d["region"] == {"x": 0, "y": 0, "w": 48, "h": 40}
assert t[0]["max"] == {"value": t[0]["max"]["value"], "x": 17, "y": 9, "channel": "G"}
assert abs(t[0]["max"]["value"] - 2.9768) < 1e-3
n = t[1]["nonfinite"]
assert n == {"reference_pixels": 0, "test_pixels": 3, "test_nan": 1, "test_inf": 2,
             "reference_nan": 0, "reference_inf": 0}, n
assert t[1]["used"] == 48 * 40 - 3 and t[1]["pixels"] == 48 * 40
assert t[2]["rmse"] == 0 and t[2]["psnr"] is None and t[2]["ssim"] == 1
agg = d["aggregate"]
assert abs(agg["mean"]["rmse"] - sum(x["rmse"] for x in t) / 3) < 1e-9
assert agg["max"]["rmse"] == max(x["rmse"] for x in t)
assert d["thresholds"] == [{"metric": "rmse", "value": 0.1, "fails_when": "above"}]
assert d["status"] == "within" and all(x["above"] == [] for x in t)
PYEOF
"$EAWDIFF" --csv ref.exr offset.exr noisy.exr >out.csv
$PY - <<'PYEOF' && ok "CSV parses" || fail "CSV"
import csv
rows = list(csv.DictReader(open("out.csv")))
assert [r["file"] for r in rows] == ["offset.exr", "noisy.exr", "(mean)", "(max)"]
assert abs(float(rows[0]["rmse"]) - 0.25) < 1e-7 and abs(float(rows[0]["psnr"]) - 12.0412) < 1e-4
assert rows[1]["max_x"] == "17" and rows[1]["max_y"] == "9" and rows[1]["max_channel"] == "G"
PYEOF
# The table: one row per test plus (mean) and (max)
"$EAWDIFF" ref.exr offset.exr noisy.exr >table.txt
grep -q "^offset.exr .* 0.25 " table.txt && grep -q "^(mean)" table.txt && grep -q "^(max)" table.txt \
    && grep -q "(17,9,G)" table.txt && ok "table" || { cat table.txt; fail "table"; }
# Layers: default Combined, --channels with a pass, and REF=TEST pairs
"$EAWDIFF" --json --no-ssim --no-flip layers.exr layers_test.exr >a.json
"$EAWDIFF" --json --no-ssim --no-flip --channels DiffDir layers.exr layers_test.exr >b.json
"$EAWDIFF" --json --no-ssim --no-flip --channels Combined=DiffDir layers.exr layers.exr >c.json
$PY - <<'PYEOF' && ok "channel selection" || fail "channel selection"
import json
a, b, c = (json.load(open(f)) for f in ("a.json", "b.json", "c.json"))
assert a["channels"] == ["ViewLayer.Combined." + x for x in "RGB"], a["channels"]
assert b["channels"] == ["ViewLayer.DiffDir." + x for x in "RGB"], b["channels"]
assert abs(b["tests"][0]["mae"] - 0.01) < 1e-6 and abs(b["tests"][0]["max"]["value"] - 0.01) < 1e-6
assert c["tests"][0]["channels"] == ["ViewLayer.DiffDir." + x for x in "RGB"]
PYEOF
# Coordinates are the image's: crop and max location include the data window origin (5,7),
# with and without a display transform.
for disp in "" "--display sRGB"; do
    # shellcheck disable=SC2086
    "$EAWDIFF" --json $disp --crop 20,14,6,5 dwref.exr dw.exr >dw.json || fail "dw $disp"
    "$EAWDIFF" --json $disp --crop 15,7,10,5 ref.exr noisy.exr >cr.json || fail "crop $disp"
    $PY - <<'PYEOF' && ok "coordinates ${disp:-linear}" || fail "coordinates ${disp:-linear}"
import json
d, c = json.load(open("dw.json")), json.load(open("cr.json"))
assert d["region"] == {"x": 20, "y": 14, "w": 6, "h": 5}, d["region"]
m = d["tests"][0]["max"]
assert (m["x"], m["y"], m["channel"]) == (22, 16, "G"), m
m = c["tests"][0]["max"]
assert (m["x"], m["y"], m["channel"]) == (17, 9, "G"), m
assert c["tests"][0]["pixels"] == 50
PYEOF
done
# Multi-part: the first part with colour by default; PART.CHANNEL or a part as a pass
for spec in "" "--channels diffuse" "--channels diffuse.R,diffuse.G,diffuse.B"; do
    # shellcheck disable=SC2086
    "$EAWDIFF" --csv --no-ssim --no-flip $spec mp_ref.exr mp_test.exr >mp.csv || fail "multi-part $spec"
    want=0.125
    [ -n "$spec" ] && want=0.5
    $PY - $want <<'PYEOF' && ok "multi-part ${spec:-default}" || fail "multi-part ${spec:-default}"
import csv, sys
r = list(csv.DictReader(open("mp.csv")))[0]
assert abs(float(r["rmse"]) - float(sys.argv[1])) < 1e-6 and abs(float(r["max"]) - float(sys.argv[1])) < 1e-6, r
PYEOF
done
# --json with an input that cannot be read: exit 2 and one error object on stdout; a usage error
# (before any file) prints none.
js=$("$EAWDIFF" --json ref.exr nosuch.exr 2>/dev/null)
[ $? -eq 2 ] || fail "--json trouble: exit status"
printf '%s\n' "$js" | $PY -c '
import json, sys
j = json.load(sys.stdin)
assert j == {"status": "error", "file": "nosuch.exr", "error": "cannot open: No such file or directory"}, j
' && ok "--json error object" || fail "--json error object: $js"
[ -z "$("$EAWDIFF" --json --bogus ref.exr ref.exr 2>/dev/null)" ] && ok "usage error: no JSON" ||
    fail "a usage error printed JSON"
finish
