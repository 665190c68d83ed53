# mk/bench.part.mk: `make bench` (time against error on the tracer scenes, tests/bench/bench.c:
# results.csv and time_vs_error.png in tests/bench/; BENCH_QUICK=1 for a short smoke run) and
# `make bench-kernel` (the filter kernel alone, tests/bench/kernel_bench.c).

$(BUILD)/kernel_bench: tests/bench/kernel_bench.c $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX) $(LDFLAGS)

$(BUILD)/bench: tests/bench/bench.c $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX) $(LDFLAGS)

.PHONY: bench-kernel
bench-kernel: $(BUILD)/kernel_bench
	$(BUILD)/kernel_bench $(BENCH_RUNS)

bench: all testdata $(BUILD)/bench
	BENCH_QUICK=$(BENCH_QUICK) sh tests/bench/bench.sh $(BUILD) $(TESTDATA) tests/bench
