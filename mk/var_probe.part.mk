# mk/var_probe.part.mk: tests/bench/auto/var_probe.c, auto mode's variance estimate without a
# variance AOV against the tracer's Variance.V (and candidate rules handed to auto mode in its
# place); built on demand: `make build/var_probe`, then `build/var_probe --dir testdata ...`.
VAR_PROBE = $(BUILD)/var_probe

$(VAR_PROBE): tests/bench/auto/var_probe.c tests/bench/auto/bench_img.h $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX)
