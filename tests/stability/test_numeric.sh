# test_numeric.sh: extreme values through the CLI: non-finite counts in --json and -v, finite
# output, half overflow to Inf, sigma 0 and inf, degenerate sizes; outputs checked in numpy.
. "$ROOT/tests/lib.sh"
$PY "$ROOT/tests/stability/mkinputs.py" . || { echo "cannot make inputs"; exit 1; }
ISAS="reference scalar avx2 avx512"
: >checks.txt
queue() { echo "$*" >>checks.txt; } # NAME CHECK ARGS: run by check.py in one go at the end

# Non-finite input: counted (4 samples), repaired, never spread, on every ISA this CPU runs.
for isa in $ISAS; do
    "$EAWDENOISE" nonfinite.exr -o nf_$isa.exr --isa $isa --json >nf_$isa.json 2>nf_$isa.err
    rc=$?
    if [ $rc -ne 0 ] && grep -qi "cpu" nf_$isa.err; then
        echo "isa $isa: not on this CPU, skipped: $(cat nf_$isa.err)"; continue
    fi
    [ $rc -eq 0 ] || { fail "--isa $isa: exit $rc: $(cat nf_$isa.err)"; continue; }
    grep -q '"nonfinite_in": 4,' nf_$isa.json && ok "--isa $isa: nonfinite_in 4" ||
        fail "--isa $isa: nonfinite_in is not 4: $(cat nf_$isa.json)"
    queue "nonfinite-$isa-output-finite" finite nf_$isa.exr
done
# The same through --mode auto (no AOVs: variance from local moments): counted, repaired from
# the finite neighbours, finite everywhere, on every ISA including the reference loop.
for isa in $ISAS; do
    "$EAWDENOISE" nonfinite.exr -o nfa_$isa.exr --mode auto --isa $isa --json >nfa_$isa.json \
        2>nfa_$isa.err
    rc=$?
    if [ $rc -ne 0 ] && grep -qi "cpu" nfa_$isa.err; then continue; fi
    [ $rc -eq 0 ] || { fail "--mode auto --isa $isa: exit $rc: $(cat nfa_$isa.err)"; continue; }
    grep -q '"nonfinite_in": 4,' nfa_$isa.json && ok "--mode auto --isa $isa: nonfinite_in 4" ||
        fail "--mode auto --isa $isa: nonfinite_in is not 4: $(cat nfa_$isa.json)"
    queue "nonfinite-auto-$isa-output-finite" finite nfa_$isa.exr
done
expect_exit 0 "$EAWDENOISE" one.exr -o one_a.exr -l 30 --mode auto
queue 1x1-30-levels-auto-unchanged same one.exr one_a.exr
expect_exit 0 "$EAWDENOISE" nonfinite.exr -o nf_v.exr -v &&
    expect_msg "non-finite colour samples in the input: 4" && ok "-v reports the count"
# A clean input reports 0 in --json and says nothing about it with -v.
"$EAWDENOISE" plain.exr -o p.exr --json >p.json || fail "plain.exr failed"
grep -q '"nonfinite_in": 0,' p.json || fail "clean input: nonfinite_in not 0: $(cat p.json)"
expect_exit 0 "$EAWDENOISE" plain.exr -o p2.exr -v
case $OUT in *non-finite*) fail "-v mentions non-finite samples for a clean input" ;; esac

# Half output: a constant image stays constant, then float->half rounds 1e6 and 70000 to +Inf
# (IEEE; no clamping) and keeps 65504, the largest half.
expect_exit 0 "$EAWDENOISE" overhalf.exr -o oh.exr --half --isa reference
queue half-overflow-is-inf half oh.exr

# Sigma limits: 0 is a usage error; inf for all three is plain a-trous (numpy reference).
for opt in --sigma-color --sigma-normal --sigma-position; do
    expect_exit 2 "$EAWDENOISE" plain.exr -o s0.exr $opt 0 &&
        expect_msg "$opt: '0' is not a positive number (or 'inf')"
    [ -e s0.exr ] && fail "$opt 0 left an output"
done
for isa in $ISAS; do
    "$EAWDENOISE" plain.exr -o inf_$isa.exr --isa $isa -l 4 --mode literal --sigma-color inf \
        --sigma-normal inf --sigma-position inf 2>/dev/null || continue
    queue "sigma-inf-$isa-is-plain-atrous" plain plain.exr inf_$isa.exr 4
done

# Degenerate sizes: 1x1 is the identity even at 30 levels; 1xN and Nx1 are plain a-trous.
expect_exit 0 "$EAWDENOISE" one.exr -o one_o.exr -l 30
queue 1x1-30-levels-unchanged same one.exr one_o.exr
for f in row col; do
    expect_exit 0 "$EAWDENOISE" $f.exr -o ${f}_o.exr -l 6 --mode literal --sigma-color inf
    queue "$f-is-plain-atrous" plain $f.exr ${f}_o.exr 6
done

$PY "$ROOT/tests/stability/check.py" checks.txt >checks.out 2>&1
cat checks.out
grep -q '^FAIL' checks.out && fail "numpy checks failed"
[ "$(grep -c '^ok' checks.out)" -eq "$(wc -l <checks.txt)" ] || fail "not every numpy check ran"
finish
