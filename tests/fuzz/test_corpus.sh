# test_corpus.sh: every seed and regression input of the fuzz targets replays cleanly through the
# targets' own code (tests/fuzz/fuzz_*.c), built with this build's compiler and sanitizers.
. "$ROOT/tests/lib.sh"
for src in "$ROOT"/tests/fuzz/fuzz_*.c; do
    t=$(basename "$src" .c)
    dir=$ROOT/tests/fuzz/corpus/$t
    [ -d "$dir" ] || { fail "$t has no seed corpus in tests/fuzz/corpus/$t"; continue; }
    n=$(ls "$dir" | wc -l)
    [ "$n" -gt 0 ] || { fail "$t: empty seed corpus"; continue; }
    # shellcheck disable=SC2086
    if ! ${CC:-cc} $CFLAGS_T -Wno-unused-function -I"$ROOT/src" -o "$t" "$src" \
        "$ROOT/tests/fuzz/replay.c" "$BUILD/libeaw.a" $LDLIBS_T >build_$t.log 2>&1; then
        cat build_$t.log
        fail "$t does not build"
        continue
    fi
    # The CLI target prints usage text; only a crash or sanitizer report matters here.
    # Under ASan (make test SANITIZE=1) an allocation above 512 MiB is an error: the regression
    # files regress-imf-attr-size*.exr made OpenEXR's C++ reader allocate 1.1 and 1.9 GB.
    if OMP_NUM_THREADS=1 ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=512:allocator_may_return_null=0 \
        ./"$t" "$dir"/* >run_$t.log 2>&1; then
        ok "$t: $n inputs replayed"
    else
        tail -n 30 run_$t.log
        fail "$t: replay failed"
    fi
    grep -q "runtime error\|AddressSanitizer" run_$t.log && fail "$t: sanitizer report" && tail -n 30 run_$t.log
done
finish
