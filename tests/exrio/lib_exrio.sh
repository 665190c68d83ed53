# tests/exrio/lib_exrio.sh: shared set-up for the exrio script tests (sourced after tests/lib.sh):
# builds the exrcmp helper against libeaw, and offers the Python/OIIO file generator.
HERE=$ROOT/tests/exrio
GEN="$PY $HERE/oiio_files.py"
[ -x "$PY" ] || skip "needs $PY"
$PY -c "import OpenImageIO, numpy" 2>/dev/null || skip "needs python3-openimageio and numpy"
[ -f "$BUILD/libeaw.a" ] || skip "needs $BUILD/libeaw.a (run through make test)"
EXRCMP=$TEST_TMP/exrcmp
# shellcheck disable=SC2086
${CC:-cc} ${CFLAGS_T:-} -I"$ROOT/src" -o "$EXRCMP" "$HERE/exrcmp.c" "$BUILD/libeaw.a" \
    ${LDLIBS_T:-} || { echo "FAIL: exrcmp does not build"; exit 1; }
