# mk/oiio_module.part.mk: eaw-oiio.so, the OpenImageIO/OpenColorIO code that eawdenoise and
# eawdiff load only when a non-EXR format, a display transform or --colorspace is used
# (src/oiio_module.c says why). Installed into $(LIBDIR)/eaw.
MODULE = $(BUILD)/eaw-oiio.so
MODULE_DIR = $(LIBDIR)/eaw
MOD_OBJ = $(BUILD)/obj/oiio_io.o $(BUILD)/obj/preview.o $(BUILD)/obj/colorspace.o
# What the module's objects use of the rest of libeaw (no undefined symbol is left: -z defs).
MOD_DEPS = $(BUILD)/obj/metrics.o $(BUILD)/obj/imageio_tmp.o $(BUILD)/obj/preview_colour.o
# The programs link only the libraries they call (OpenEXR, libgomp, libstdc++ for exrio_imf.cpp).
LDLIBS_PROG = -Wl,--as-needed $(LDLIBS_BASE) -lstdc++ -Wl,--no-as-needed

all: $(MODULE)
$(BUILD)/eawdenoise $(BUILD)/eawdiff: | $(MODULE)

$(MODULE): $(MOD_OBJ) $(MOD_DEPS)
	$(CXX) -shared -Wl,-z,defs -Wl,-Bsymbolic -o $@ $^ $(LDLIBS_CXX) -lm -fopenmp $(SANFLAGS) \
	    $(LDFLAGS)

# The install directory is compiled in as the last place to look (after the program's own
# directory and BINDIR/../lib/eaw). It does not force a rebuild when PREFIX changes: the suite's
# `make install PREFIX=...` must not relink a tree built with other flags (SANITIZE=1).
$(BUILD)/obj/oiio_module.o: CFLAGS_BASE += -DEAW_MODULE_DIR='"$(MODULE_DIR)"'

.PHONY: install-module uninstall-module
install: install-module
install-module: $(MODULE)
	install -d $(DESTDIR)$(MODULE_DIR)
	install -m 755 $(MODULE) $(DESTDIR)$(MODULE_DIR)/

uninstall: uninstall-module
uninstall-module:
	rm -f $(DESTDIR)$(MODULE_DIR)/eaw-oiio.so
	rmdir $(DESTDIR)$(MODULE_DIR) 2>/dev/null || true
