# test_errors.sh: every CLI error gives the exact exit status and message, no output, input intact.
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/cli/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
printf 'this is not an EXR file\n' > notexr.exr
INPUTS=$(ls *.exr)
sum0=$(cat $INPUTS | md5sum)

# no_output OUT: the failed run left neither OUT nor any temporary beside it.
no_output() {
    [ -e "$1" ] && fail "output $1 was left behind"
    d=$(dirname "$1")
    ls -a "$d" 2>/dev/null | grep -q 'eawtmp' && fail "temporary file left in $d"
    return 0
}

expect_exit 1 "$EAWDENOISE" nosuch.exr -o out.exr &&
    expect_msg "eawdenoise: nosuch.exr: " && expect_msg "No such file or directory"
no_output out.exr

expect_exit 1 "$EAWDENOISE" notexr.exr -o out.exr &&
    expect_msg "eawdenoise: notexr.exr: " && expect_msg "not an OpenEXR file"
no_output out.exr

expect_exit 1 "$EAWDENOISE" nocolor.exr -o out.exr &&
    expect_msg "eawdenoise: nocolor.exr: no colour channels" && expect_msg "passes in the file: N" &&
    expect_msg "--color"
no_output out.exr

expect_exit 1 "$EAWDENOISE" grey.exr -o out.exr &&
    expect_msg "eawdenoise: grey.exr: no colour channels (Combined.R/G/B, Noisy Image or R,G,B); passes in the file: Y, Z; none has three channels (.R/.G/.B or .X/.Y/.Z) to be the colour" &&
    case $OUT in *--color*) fail "--color suggested for a file with no three-channel pass" ;; esac
no_output out.exr

expect_exit 1 "$EAWDENOISE" twolayers.exr -o out.exr &&
    expect_msg "eawdenoise: twolayers.exr: 2 view layers with colour (Bg, Fg); pick one with --layer NAME"
no_output out.exr
expect_exit 0 "$EAWDENOISE" twolayers.exr --layer Fg -o two_fg.exr
expect_exit 1 "$EAWDENOISE" twolayers.exr --layer Nope -o out.exr &&
    expect_msg "no view layer 'Nope' with colour; layers with colour: Bg, Fg"
no_output out.exr

expect_exit 1 "$EAWDENOISE" color.exr --normal-file normal_small.exr -o out.exr &&
    expect_msg "eawdenoise: normal_small.exr: size 20x12 differs from the colour image's 40x24"
no_output out.exr
expect_exit 1 "$EAWDENOISE" color.exr --normal-file normal_offset.exr -o out.exr &&
    expect_msg "eawdenoise: normal_offset.exr: data window (3,2)-(42,25) differs from the colour image's (0,0)-(39,23)"
no_output out.exr
expect_exit 1 "$EAWDENOISE" color.exr --normal-file nosuch.exr -o out.exr &&
    expect_msg "eawdenoise: nosuch.exr: "
no_output out.exr

expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --bogus &&
    expect_msg "eawdenoise: unknown option '--bogus'; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr -Z && expect_msg "unknown option '-Z'"
# A value error of an option reached by a prefix names the prefix (OIDN's --is is not --isa).
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --is 1.0 &&
    expect_msg "eawdenoise: --isa: unknown instruction set '1.0' (--is is taken as --isa) (known:"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --mo=lit &&
    expect_msg "--mode: unknown mode 'lit' (--mo is taken as --mode)"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --isa 1.0 &&
    expect_msg "unknown instruction set '1.0' (known:"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --levels abc &&
    expect_msg "eawdenoise: --levels: 'abc' is not a whole number from 1 to 30"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --levels 31 && expect_msg "from 1 to 30"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --sigma-color -1 &&
    expect_msg "eawdenoise: --sigma-color: '-1' is not a positive number (or 'inf')"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --sigma-normal nan && expect_msg "'nan' is not a positive"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --sigma-position 1x && expect_msg "'1x' is not"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --compression lzw &&
    expect_msg "--compression: unknown compression 'lzw'"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --max-memory lots &&
    expect_msg "--max-memory: 'lots' is not a size"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --mode magic && expect_msg "--mode: unknown mode 'magic'"
expect_exit 2 "$EAWDENOISE" generic.exr -o && expect_msg "option '-o' needs a value"
expect_exit 2 "$EAWDENOISE" generic.exr && expect_msg "no output: give -o OUTPUT.exr"
expect_exit 2 "$EAWDENOISE" && expect_msg "no input file"
expect_exit 2 "$EAWDENOISE" generic.exr color.exr -o out.exr && expect_msg "'color.exr' is extra"
no_output out.exr

# Output equal to an input, by name or through another path to the same file.
expect_exit 2 "$EAWDENOISE" generic.exr -o generic.exr &&
    expect_msg "eawdenoise: generic.exr: output would overwrite the input"
expect_exit 2 "$EAWDENOISE" generic.exr -o ./generic.exr && expect_msg "output would overwrite the input"
ln -s generic.exr link.exr
expect_exit 2 "$EAWDENOISE" link.exr -o generic.exr && expect_msg "output would overwrite the input"
expect_exit 2 "$EAWDENOISE" color.exr --normal-file normal.exr -o normal.exr &&
    expect_msg "output would overwrite the normal input"

# Unwritable output: a missing directory, and a file system that refuses new files.
expect_exit 1 "$EAWDENOISE" generic.exr -o nodir/out.exr &&
    expect_msg "eawdenoise: nodir/out.exr: "
no_output nodir/out.exr
expect_exit 1 "$EAWDENOISE" generic.exr -o /proc/eawtest.exr && expect_msg "eawdenoise: /proc/eawtest.exr: "
no_output /proc/eawtest.exr

# Memory limit refuses before decoding (40x24x9 floats = 34560 bytes).
expect_exit 1 "$EAWDENOISE" generic.exr -o out.exr --max-memory 1K &&
    expect_msg "eawdenoise: generic.exr: " && expect_msg "max-memory"
no_output out.exr

# With --json a failed run still prints one object on stdout (the error on stderr as ever).
js=$("$EAWDENOISE" nosuch.exr -o out.exr --json 2>/dev/null)
[ $? -eq 1 ] || fail "--json failure: exit status"
printf '%s\n' "$js" | $PY -c '
import json, sys
j = json.load(sys.stdin)
assert j == {"status": "failed", "input": "nosuch.exr", "output": "out.exr", "file": "nosuch.exr",
             "error": "cannot open: No such file or directory"}, j
' && ok "--json failure object" || fail "--json failure object: $js"
no_output out.exr

# A sequence that fails before any frame prints the same failure object (the patterns as its
# files); a --skip-existing skip prints a skipped object as a sequence's frame; a report that
# stdout cannot take is exit 1 with a message, not silence.
js=$("$EAWDENOISE" 'nodir/g_####.exr' -o 'o_####.exr' --json 2>/dev/null)
[ $? -eq 1 ] || fail "--json sequence set-up failure: exit status"
printf '%s\n' "$js" | $PY -c '
import json, sys
j = json.load(sys.stdin)
assert j["status"] == "failed" and j["input"] == "nodir/g_####.exr" and j["output"] == "o_####.exr", j
assert j["error"].startswith("nodir/g_####.exr: cannot read the directory nodir/"), j
' && ok "--json sequence set-up failure object" || fail "--json sequence set-up failure: $js"
expect_exit 0 "$EAWDENOISE" generic.exr -o skipme.exr -q
js=$("$EAWDENOISE" generic.exr -o skipme.exr --skip-existing --json 2>/dev/null)
[ "$js" = '{"status": "skipped", "input": "generic.exr", "output": "skipme.exr"}' ] &&
    ok "--json skipped object" || fail "--json skip-existing: $js"
if [ -w /dev/full ]; then
    "$EAWDENOISE" generic.exr -o full.exr --json >/dev/full 2>full.err
    [ $? -eq 1 ] && [ "$(cat full.err)" = "eawdenoise: stdout: could not write the report: No space left on device" ] &&
        ok "--json to a full stdout" || fail "--json to a full stdout: $(cat full.err)"
    mkdir -p fseq && cp generic.exr fseq/f_0001.exr
    "$EAWDENOISE" 'fseq/f_####.exr' -o 'fseq/o_####.exr' --json -q >/dev/full 2>full.err
    [ $? -eq 1 ] && grep -q "could not write the report" full.err &&
        ok "sequence --json to a full stdout" || fail "sequence --json to a full stdout: $(cat full.err)"
fi
rm -f skipme.exr full.exr

# Options that would do nothing are usage errors, not silently ignored.
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --zip-level 5 --compression piz &&
    expect_msg "eawdenoise: --zip-level applies to zip and zips compression only; drop it or add --compression zip; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --display sRGB &&
    expect_msg "eawdenoise: --display sets the preview's display transform: it needs --preview FILE.png; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --view Filmic &&
    expect_msg "eawdenoise: --view sets the preview's display transform: it needs --preview FILE.png"
expect_exit 2 "$EAWDENOISE" --list generic.exr --json &&
    expect_msg "eawdenoise: --list prints the channel mapping as text; drop --json; see 'eawdenoise --help'"
no_output out.exr
# One input: sequence-only options and a pattern output or preview are usage errors (the output
# was written as 'o_####.exr' literally; --missing and friends did nothing).
expect_exit 2 "$EAWDENOISE" generic.exr -o 'o_####.exr' &&
    expect_msg "eawdenoise: the output 'o_####.exr' has a frame number but the input 'generic.exr' has none; give a pattern input (f_####.exr) or a plain output; see 'eawdenoise --help'"
no_output 'o_####.exr'
expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr --preview 'p_####.png' &&
    expect_msg "the preview 'p_####.png' has a frame number but the input 'generic.exr' has none"
for opt in "--missing skip" "--pipeline-depth 2" "--shard-mode block"; do
    expect_exit 2 "$EAWDENOISE" generic.exr -o out.exr $opt &&
        expect_msg "eawdenoise: ${opt%% *} applies to sequences: 'generic.exr' has no frame number (####); drop it"
done
no_output out.exr
expect_exit 0 "$EAWDENOISE" generic.exr -o zips.exr --zip-level 5 --compression zips -q &&
    ok "--zip-level with zips"

[ "$(cat $INPUTS | md5sum)" = "$sum0" ] || fail "an input file changed"

# --help and --version go to stdout with exit 0.
expect_exit 0 "$EAWDENOISE" --help && expect_msg "Usage: eawdenoise INPUT.exr -o OUTPUT.exr"
[ -n "$("$EAWDENOISE" --help 2>/dev/null)" ] || fail "--help wrote nothing to stdout"
expect_exit 0 "$EAWDENOISE" --version && expect_msg "eawdenoise 0.2.0"
finish
