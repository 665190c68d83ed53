# mk/montage.part.mk: `make bench-montage`: at 1 spp, input | literal at its oracle-best sigmas |
# auto, with error maps, per tracer scene (tests/bench/montage.sh; about 1 minute). Part of
# `make bench`; writes tests/bench/montage_1spp.png and montage_1spp.txt.
.PHONY: bench-montage
bench: bench-montage
bench-montage: all | testdata
	nice -n 10 sh tests/bench/montage.sh $(BUILD) $(TESTDATA) tests/bench 1
