# mk/testdata.part.mk: `make testdata` renders the standard scenes, inputs and references into
# $(TESTDATA)/ (never committed). Files are remade only when the tracer's sources change.
#
#   testdata/<scene>_{1,4,16}spp.exr   256x256 noisy inputs (seed = spp)
#   testdata/<scene>_ref.exr           reference: spp doubled from TD_REF_SPP until its standard
#                                      error <= 1/10 of the 16-spp input's RMSE (in its header)
#   testdata/atrium_1080p_4spp.exr     1920x1080 input for speed measurements
#   testdata/*.log                     eawtrace --stats: rays, seconds, rays/s

TESTDATA ?= testdata
TD_SCENES = box atrium shadows sky glossy
TD_SIZE = 256x256
TD_REF_SPP ?= 2048
TD_REF_SEED = 1000
TD_INPUTS = $(foreach s,$(TD_SCENES),$(foreach n,1 4 16,$(TESTDATA)/$(s)_$(n)spp.exr))
TD_REFS = $(TD_SCENES:%=$(TESTDATA)/%_ref.exr)
TD_1080 = $(TESTDATA)/atrium_1080p_4spp.exr
# What the images depend on: the tracer's code, not the binary's link time (a libeaw change
# elsewhere must not trigger a long re-render) nor this file (after changing a recipe's
# arguments here, delete the affected files).
TD_DEPS = $(TRACE_C) $(wildcard testdata-gen/*.h)
TD_RUN = $(BUILD)/eawtrace -q --stats

testdata: $(TD_INPUTS) $(TD_REFS) $(TD_1080)
	@cat $(TESTDATA)/*.log | awk '/rays in/ { for (i = 1; i <= NF; i++) { \
	    if ($$(i+1) == "rays") r += $$i; if ($$(i+1) == "s,") t += $$i } } \
	    END { printf "testdata: %s up to date; %.0f rays in %.1f s render time, %.2f Mrays/s\n", \
	    "$(TESTDATA)/", r, t, (t > 0 ? r / t / 1e6 : 0) }'

define td_input
$(TESTDATA)/%_$(1)spp.exr: $(TD_DEPS) | $(BUILD)/eawtrace
	@mkdir -p $(TESTDATA)
	$(TD_RUN) --scene $$* --size $(TD_SIZE) --spp $(1) --seed $(1) -o $$@ 2>$$@.log || { cat $$@.log; exit 1; }
endef
$(foreach n,1 4 16,$(eval $(call td_input,$(n))))

$(TESTDATA)/%_ref.exr: $(TESTDATA)/%_16spp.exr $(TD_DEPS) | $(BUILD)/eawtrace
	$(TD_RUN) --scene $* --size $(TD_SIZE) --spp $(TD_REF_SPP) --seed $(TD_REF_SEED) \
	    --ref-check $< --ref-ratio 0.1 -o $@ 2>$@.log || { cat $@.log; exit 1; }

$(TD_1080): $(TD_DEPS) | $(BUILD)/eawtrace
	@mkdir -p $(TESTDATA)
	$(TD_RUN) --scene atrium --size 1920x1080 --spp 4 --seed 4 -o $@ 2>$@.log || { cat $@.log; exit 1; }
