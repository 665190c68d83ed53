# mk/auto.part.mk: tests/bench/auto: literal over an oracle sigma grid against --mode auto on the
# tracer scenes (needs `make testdata`). `make bench-auto` prints relMSE/SSIM tables, the 1080p
# time of literal and auto side by side (scratch as each allocates it, with an eaw_workspace kept
# across calls as a sequence does, and cold as a single-frame run meets it), and the time and
# error of each skip.
BENCH_AUTO = $(BUILD)/bench_auto
BENCH_AUTO_ARGS ?=

$(BENCH_AUTO): tests/bench/auto/bench_auto.c tests/bench/auto/bench_img.h $(LIBA)
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -o $@ $< $(LIBA) $(LDLIBS_BASE) $(LDLIBS_CXX)

.PHONY: bench-auto
# Part of `make bench` (mk/bench.part.mk defines its recipe; this only adds a prerequisite).
bench: bench-auto
bench-auto: $(BENCH_AUTO) | testdata
	nice -n 10 $(BENCH_AUTO) --dir $(TESTDATA) $(BENCH_AUTO_ARGS)
	nice -n 10 $(BENCH_AUTO) --dir $(TESTDATA) --time-1080 --reps 11 --variant '' --variant ws=1
	nice -n 10 $(BENCH_AUTO) --dir $(TESTDATA) --time-1080 --reps 11 --cold
	nice -n 10 $(BENCH_AUTO) --dir $(TESTDATA) --skips

# The auto-mode level kernel vectorises (exp polynomial, fminf, fabsf) only without errno/trap
# semantics and with finite math; auto.c hands it finite planes only (non-finite guides are
# replaced by 0 where their pixels are already excluded).
AUTO_KERNEL_FLAGS = -fno-math-errno -fno-trapping-math -fno-signed-zeros -ffinite-math-only
$(BUILD)/obj/auto_kernel.o $(BUILD)/obj/auto_kernel_avx2.o $(BUILD)/obj/auto_kernel_avx512.o: \
    CFLAGS_BASE += $(AUTO_KERNEL_FLAGS)
# sqrtf inline (no errno to set) in the set-up loops, and no trapping math: with it GCC sinks the
# float work of a select into a branch and the set-up loops do not vectorise. Values are IEEE as
# before (neither flag changes a result; nothing reads the exception flags).
$(BUILD)/obj/auto.o $(BUILD)/obj/auto_filter_avx2.o $(BUILD)/obj/auto_filter_avx512.o \
    $(BUILD)/obj/auto_estimate.o $(BUILD)/obj/auto_albedo.o \
    $(BUILD)/obj/auto_moments_avx2.o $(BUILD)/obj/auto_moments_avx512.o \
    $(BUILD)/obj/auto_footprint_avx2.o $(BUILD)/obj/auto_footprint_avx512.o: \
    CFLAGS_BASE += -fno-math-errno -fno-trapping-math
# The set-up loops mix byte masks with float planes: without AVX-512BW they do not vectorise at
# 512 bits (1080p, one thread: set-up 0.86x of literal's filter time with it left out, 0.74x
# with it). auto.c runs this copy only on a CPU that has AVX-512BW.
$(BUILD)/obj/auto_filter_avx512.o: CFLAGS_BASE += -mavx512bw
