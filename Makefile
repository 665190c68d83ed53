# Makefile: builds libeaw, eawdenoise, eawdiff and eawtrace; runs tests, demo and bench.
#
#   make            build everything into $(BUILD) (default build/)
#   make deps       install missing Debian packages (apt-get, as root)
#   make test       build and run the whole suite; SANITIZE=1 for ASan+UBSan
#   make demo       trace a scene, denoise it, print the error before and after
#   make bench      time against error, side by side (tests/bench/)
#   make install    PREFIX=/usr/local DESTDIR= MANDIR=$(PREFIX)/share/man

PREFIX ?= /usr/local
MANDIR ?= $(PREFIX)/share/man
DESTDIR ?=
CC ?= cc
CXX ?= g++
# `make` sets CC=cc by default; keep it unless the user overrides it.

SANITIZE ?=
ifeq ($(SANITIZE),1)
BUILD ?= build-san
SANFLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
else
BUILD ?= build
SANFLAGS =
endif

OPT ?= -O2
PKGS_C = OpenEXR
CFLAGS_BASE = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra $(OPT) -g \
              -fopenmp -fPIC $(SANFLAGS) -Isrc $(shell pkg-config --cflags $(PKGS_C) 2>/dev/null)
CXXFLAGS_BASE = -std=c++17 -Wall -Wextra $(OPT) -g -fopenmp -fPIC $(SANFLAGS) -Isrc \
                $(shell pkg-config --cflags OpenImageIO OpenColorIO 2>/dev/null)
LDLIBS_BASE = $(shell pkg-config --libs $(PKGS_C) 2>/dev/null) -lm -fopenmp $(SANFLAGS)
LDLIBS_CXX = $(shell pkg-config --libs OpenImageIO OpenColorIO 2>/dev/null) -lstdc++

# Every src/*.c except the programs' mains is library code; per-ISA files get their flags.
PROG_SRC = src/eawdenoise.c src/eawdiff.c
LIB_C = $(filter-out $(PROG_SRC),$(wildcard src/*.c))
LIB_CXX = $(wildcard src/*.cpp)
LIB_OBJ = $(LIB_C:src/%.c=$(BUILD)/obj/%.o)
CXX_OBJ = $(LIB_CXX:src/%.cpp=$(BUILD)/obj/%.o)
TRACE_C = $(wildcard testdata-gen/*.c)
TRACE_OBJ = $(TRACE_C:testdata-gen/%.c=$(BUILD)/obj/trace/%.o)

BINS = $(BUILD)/eawdenoise $(if $(wildcard src/eawdiff.c),$(BUILD)/eawdiff) \
       $(if $(TRACE_C),$(BUILD)/eawtrace)
LIBA = $(BUILD)/libeaw.a
# Before 1.0 the ABI may change with the minor version (eaw.h), so the soname carries it then.
EAW_MAJOR = $(word 1,$(subst ., ,$(EAW_VERSION)))
SONAME = libeaw.so.$(EAW_MAJOR)$(if $(filter 0,$(EAW_MAJOR)),.$(word 2,$(subst ., ,$(EAW_VERSION))))
LIBSO = $(BUILD)/libeaw.so.$(EAW_VERSION)
EAW_VERSION = $(shell sed -n 's/^\#define EAW_VERSION_STRING "\(.*\)"/\1/p' src/eaw.h)
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig

.PHONY: all deps deps-check deps-test deps-test-check test test-farm demo bench testdata install uninstall clean fuzz
.DEFAULT_GOAL := all

all: deps-check $(BINS) $(LIBSO)

include mk/deps.mk
-include mk/*.part.mk

$(BUILD)/obj/%.o: src/%.c $(wildcard src/*.h) | $(BUILD)/obj
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -c $< -o $@

$(BUILD)/obj/%_avx2.o: src/%_avx2.c $(wildcard src/*.h) | $(BUILD)/obj
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -mavx2 -mfma -c $< -o $@

$(BUILD)/obj/%_avx512.o: src/%_avx512.c $(wildcard src/*.h) | $(BUILD)/obj
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -mavx512f -mavx512dq -mavx512vl -mavx2 -mfma -c $< -o $@

$(BUILD)/obj/%.o: src/%.cpp $(wildcard src/*.h) | $(BUILD)/obj
	$(CXX) $(CXXFLAGS_BASE) $(CXXFLAGS) -c $< -o $@

$(BUILD)/obj/trace/%.o: testdata-gen/%.c $(wildcard testdata-gen/*.h) $(wildcard src/*.h) | $(BUILD)/obj/trace
	$(CC) $(CFLAGS_BASE) $(CFLAGS) -Itestdata-gen -c $< -o $@

# Order-only on deps-check so that on a fresh machine the packages exist before any compile
# (pkg-config is expanded lazily, at recipe time).
$(BUILD)/obj $(BUILD)/obj/trace: | deps-check
	mkdir -p $@

$(LIBA): $(LIB_OBJ) $(filter-out $(MOD_OBJ),$(CXX_OBJ))
	rm -f $@
	ar rcs $@ $^

# The shared library for embedding: the same objects, with a soname.
$(LIBSO): $(LIB_OBJ) $(CXX_OBJ)
	$(CXX) -shared -Wl,-soname,$(SONAME) -o $@ $^ $(LDLIBS_BASE) $(LDLIBS_CXX) $(LDFLAGS)

$(BUILD)/eawdenoise: $(BUILD)/obj/eawdenoise.o $(LIBA)
	$(CXX) -o $@ $^ $(LDLIBS_PROG) $(LDFLAGS)

$(BUILD)/eawdiff: $(BUILD)/obj/eawdiff.o $(LIBA)
	$(CXX) -o $@ $^ $(LDLIBS_PROG) $(LDFLAGS)

$(BUILD)/eawtrace: $(TRACE_OBJ) $(LIBA)
	$(CXX) -o $@ $^ -lembree3 $(LDLIBS_BASE) $(LDLIBS_CXX) $(LDFLAGS)

# The suite: tests/run builds each unit test against libeaw and runs every script.
test: deps-test-check all
	BUILD=$(BUILD) CC="$(CC)" CFLAGS_T="$(CFLAGS_BASE)" LDLIBS_T="$(abspath $(MOD_OBJ) $(LIBA)) $(LDLIBS_BASE) $(LDLIBS_CXX)" \
	    sh tests/run

demo: all
	sh tests/demo.sh $(BUILD)

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(LIBDIR) \
	    $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 755 $(BINS) $(DESTDIR)$(PREFIX)/bin/
	install -m 644 man/*.1 $(DESTDIR)$(MANDIR)/man1/
	install -m 644 $(LIBA) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(LIBSO) $(DESTDIR)$(LIBDIR)/
	ln -sf libeaw.so.$(EAW_VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libeaw.so
	install -m 644 src/eaw.h $(DESTDIR)$(INCLUDEDIR)/
	sed -e 's|@PREFIX@|$(PREFIX)|; s|@LIBDIR@|$(LIBDIR)|; s|@INCLUDEDIR@|$(INCLUDEDIR)|' \
	    -e 's|@VERSION@|$(EAW_VERSION)|' src/eaw.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/eaw.pc

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/eawdenoise $(DESTDIR)$(PREFIX)/bin/eawdiff \
	      $(DESTDIR)$(PREFIX)/bin/eawtrace
	rm -f $(DESTDIR)$(MANDIR)/man1/eawdenoise.1 $(DESTDIR)$(MANDIR)/man1/eawdiff.1 \
	      $(DESTDIR)$(MANDIR)/man1/eawtrace.1
	rm -f $(DESTDIR)$(LIBDIR)/libeaw.a $(DESTDIR)$(LIBDIR)/libeaw.so \
	      $(DESTDIR)$(LIBDIR)/$(SONAME) $(DESTDIR)$(LIBDIR)/libeaw.so.$(EAW_VERSION) \
	      $(DESTDIR)$(INCLUDEDIR)/eaw.h $(DESTDIR)$(PKGCONFIGDIR)/eaw.pc

clean:
	rm -rf build build-san build-*
