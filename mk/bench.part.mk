# mk/bench.part.mk: `make bench-kernel` times the filter kernel alone (tests/bench/kernel_bench.c).

$(BUILD)/kernel_bench: tests/bench/kernel_bench.c $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX) $(LDFLAGS)

.PHONY: bench-kernel
bench-kernel: $(BUILD)/kernel_bench
	$(BUILD)/kernel_bench $(BENCH_RUNS)
