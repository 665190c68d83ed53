# mk/colordist.part.mk: `make bench-colordist` measures the colour distance on log(1+c) against
# linear c (tests/bench/colordist.c, issue 9) on the tracer scenes (needs `make testdata`).
$(BUILD)/colordist: tests/bench/colordist.c $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX)

# `make bench` runs it too (issue 9: measured in make bench against linear).
.PHONY: bench-colordist
bench: bench-colordist
bench-colordist: $(BUILD)/colordist | testdata
	nice -n 10 sh tests/bench/colordist.sh $(BUILD)/colordist $(TESTDATA)
