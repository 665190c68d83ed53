# test_oidn.sh: oidnDenoise's command line, with only the command name changed, works as
# eawdenoise(1) (OIDN COMPATIBILITY) documents: --hdr = INPUT, --alb, --nrm, -o, --ldr.
. "$ROOT/tests/lib.sh"
F="$PY $ROOT/tests/formats/fmt.py"
$F make s || { echo "cannot make inputs"; exit 1; }
cp s_c.pfm c.pfm && cp s_a.pfm a.pfm && cp s_n.pfm n.pfm

expect_exit 0 "$EAWDENOISE" --hdr c.pfm --alb a.pfm --nrm n.pfm -o out.pfm
expect_exit 0 "$EAWDENOISE" c.pfm --albedo-file a.pfm --normal-file n.pfm -o long.pfm
cmp -s out.pfm long.pfm && ok "--hdr/--alb/--nrm = INPUT/--albedo-file/--normal-file" ||
    fail "the OIDN spellings give another result"
$F differ out.pfm c.pfm 0.01 >/dev/null && ok "it denoised" || fail "output = input"
# Order does not matter, as with oidnDenoise.
expect_exit 0 "$EAWDENOISE" -o out2.pfm --nrm n.pfm --alb a.pfm --hdr c.pfm &&
    cmp -s out2.pfm out.pfm && ok "options in any order" || fail "option order changed the result"
# --ldr FILE: an sRGB-encoded input, = INPUT --colorspace sRGB.
expect_exit 0 "$EAWDENOISE" --ldr c.pfm --nrm n.pfm -o ldr.pfm &&
    expect_exit 0 "$EAWDENOISE" c.pfm --colorspace sRGB --normal-file n.pfm -o cs.pfm &&
    cmp -s ldr.pfm cs.pfm && ok "--ldr = --colorspace sRGB" || fail "--ldr"
# Two inputs are a usage error, as is an OIDN option we do not have (documented).
expect_exit 2 "$EAWDENOISE" --hdr c.pfm --ldr c.pfm -o x.pfm &&
    expect_msg "eawdenoise: one input at a time; 'c.pfm' is extra ('c.pfm' came first); see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" --hdr c.pfm c.pfm -o x.pfm &&
    expect_msg "eawdenoise: one input at a time; 'c.pfm' is extra; see 'eawdenoise --help'"
expect_exit 2 "$EAWDENOISE" --hdr c.pfm --clean_aux -o x.pfm &&
    expect_msg "eawdenoise: unknown option '--clean_aux'; see 'eawdenoise --help'"
[ -e x.pfm ] && fail "a failed run wrote x.pfm"
# The man page documents the section this test relies on.
grep -q '^\.SH OIDN COMPATIBILITY$' "$ROOT/man/eawdenoise.1" && ok "man page section" ||
    fail "man/eawdenoise.1 lacks OIDN COMPATIBILITY"
finish
