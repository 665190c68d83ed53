# mk/exrio.part.mk: the C++ DWA fallback of exrio needs OpenEXR's and Imath's include dirs.
$(BUILD)/obj/exrio_imf.o: CXXFLAGS += $(shell pkg-config --cflags OpenEXR 2>/dev/null)
