# fuzz.part.mk: libFuzzer targets (clang-14, ASan+UBSan) over EXR reading and the command line.
#
#   make fuzz                        build $(FUZZ_BUILD)/fuzz_* (default build-fuzz/)
#   make fuzz-run FUZZ_SECONDS=60    run each target in turn for FUZZ_SECONDS, seeded from
#                                    tests/fuzz/corpus/<target>/; new inputs go to
#                                    $(FUZZ_BUILD)/corpus/<target>/, crashes to
#                                    $(FUZZ_BUILD)/artifacts/
# Regressions (crashes found here) go into tests/bad-input/ or tests/fuzz/corpus/, which
# tests/fuzz/test_corpus.sh replays in `make test`.

FUZZ_BUILD ?= build-fuzz
FUZZ_CC ?= clang-14
FUZZ_CXX ?= clang++-14
FUZZ_SECONDS ?= 60
# A fixed seed makes a CI run repeatable (same corpus, same mutations); explore with FUZZ_SEED=0
# (libFuzzer then picks one) and long FUZZ_SECONDS on a workstation.
FUZZ_SEED ?= 1
FUZZ_JOBS_NICE ?= nice -n 10
FUZZ_TARGETS = $(patsubst tests/fuzz/%.c,%,$(filter-out tests/fuzz/replay.c,$(wildcard tests/fuzz/fuzz_*.c)))
FUZZ_SAN = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -O1 -g \
              -fopenmp -fPIC $(FUZZ_SAN) -fsanitize=fuzzer-no-link -Isrc \
              $(shell pkg-config --cflags OpenEXR 2>/dev/null)
FUZZ_CXXFLAGS = -std=c++17 -Wall -Wextra -O1 -g -fopenmp -fPIC $(FUZZ_SAN) -fsanitize=fuzzer-no-link \
                -Isrc $(shell pkg-config --cflags OpenEXR OpenImageIO OpenColorIO 2>/dev/null)
FUZZ_LIBS = $(shell pkg-config --libs OpenEXR 2>/dev/null) -lm -fopenmp $(LDLIBS_CXX)
FUZZ_OBJ = $(LIB_C:src/%.c=$(FUZZ_BUILD)/obj/%.o) $(LIB_CXX:src/%.cpp=$(FUZZ_BUILD)/obj/%.o)
FUZZ_ISAFLAGS_avx2 = -mavx2 -mfma
FUZZ_ISAFLAGS_avx512 = -mavx512f -mavx512dq -mavx512vl -mavx2 -mfma

.PHONY: fuzz fuzz-run

fuzz: $(FUZZ_TARGETS:%=$(FUZZ_BUILD)/%)

$(FUZZ_BUILD)/obj:
	mkdir -p $@

# The row kernels (atrous_*.c, auto_kernel*.c: dozens of always-inlined instantiations) take
# clang-14 minutes each at -O1 under ASan+UBSan (auto_kernel_avx512.c: over 2 min and 1.7 GB),
# which made the fuzz build the longest CI stage; at -O0 they take seconds, still instrumented.
FUZZ_O0 = $(if $(filter atrous_fast atrous_avx2 atrous_avx512 auto_kernel auto_kernel_avx2 auto_kernel_avx512,$*),-O0)

$(FUZZ_BUILD)/obj/%.o: src/%.c $(wildcard src/*.h) | $(FUZZ_BUILD)/obj
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_O0) \
	    $(if $(findstring _avx512,$*),$(FUZZ_ISAFLAGS_avx512),$(if $(findstring _avx2,$*),$(FUZZ_ISAFLAGS_avx2))) \
	    -c $< -o $@

$(FUZZ_BUILD)/obj/%.o: src/%.cpp $(wildcard src/*.h) | $(FUZZ_BUILD)/obj
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -c $< -o $@

$(FUZZ_BUILD)/libeaw-fuzz.a: $(FUZZ_OBJ)
	rm -f $@
	ar rcs $@ $^

# An archive, so that a target pulls in only the objects it uses; linked as C++ (exrio_imf.cpp).
$(FUZZ_BUILD)/obj/fuzz_%.o: tests/fuzz/fuzz_%.c $(wildcard src/*.h) src/eawdenoise.c | $(FUZZ_BUILD)/obj
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Wno-unused-function -c $< -o $@

# The OpenImageIO/OpenColorIO objects are linked as objects: the archive's weak wrappers
# (oiio_module.c) would otherwise be picked and look for eaw-oiio.so.
FUZZ_MOD_OBJ = $(FUZZ_BUILD)/obj/oiio_io.o $(FUZZ_BUILD)/obj/preview.o $(FUZZ_BUILD)/obj/colorspace.o
$(FUZZ_BUILD)/fuzz_%: $(FUZZ_BUILD)/obj/fuzz_%.o $(FUZZ_MOD_OBJ) $(FUZZ_BUILD)/libeaw-fuzz.a
	$(FUZZ_CXX) $(FUZZ_SAN) -fsanitize=fuzzer -o $@ $^ $(FUZZ_LIBS)

# One target at a time (the machine is shared); OMP_NUM_THREADS=1 keeps each to one core. An
# allocation above 512 MiB counts as a finding (a header must not buy that much memory).
fuzz-run: fuzz
	@set -e; for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/artifacts; \
	    echo "fuzz-run: $$t for $(FUZZ_SECONDS) s"; \
	    rc=0; OMP_NUM_THREADS=1 $(FUZZ_JOBS_NICE) $(FUZZ_BUILD)/$$t -max_total_time=$(FUZZ_SECONDS) -seed=$(FUZZ_SEED) \
	        -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -max_len=65536 -close_fd_mask=3 \
	        -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$t- \
	        $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t >$(FUZZ_BUILD)/$$t.log 2>&1 || rc=$$?; \
	    grep -E '^#[0-9]+ +(INITED|DONE)|^stat::number_of_executed|ERROR|SUMMARY|Test unit written' \
	        $(FUZZ_BUILD)/$$t.log || true; \
	    if [ $$rc -ne 0 ]; then echo "fuzz-run: $$t failed (exit $$rc): $(FUZZ_BUILD)/$$t.log"; exit 1; fi; \
	done
