# mk/deps.mk: the Debian 12 packages the build and the suite need, installed only when missing.

DEB_PKGS = gcc g++ make pkg-config libopenexr-dev libimath-dev openexr libopenimageio-dev \
           openimageio-tools libopencolorio-dev opencolorio-tools libembree-dev gnuplot-nox \
           python3-numpy python3-openimageio clang-14 libclang-rt-14-dev \
           fonts-dejavu-core libdeflate0

# Only the suite needs these: genuine peers and files (Blender, POV-Ray, GNU parallel, skimage),
# and strace (which system calls a write makes).
DEB_TEST_PKGS = blender python3-skimage povray parallel strace

# Prints the missing ones (empty when all are there).
DEB_MISSING = $(call deb_missing,$(DEB_PKGS))
DEB_TEST_MISSING = $(call deb_missing,$(DEB_TEST_PKGS))
deb_missing = $(shell for p in $(1); do \
    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
    done)

deps:
	@$(call deb_install,$(DEB_MISSING))

deps-test:
	@$(call deb_install,$(DEB_TEST_MISSING))

deb_install = missing="$(1)"; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	echo "deps: installing $$missing"; \
	if [ "$$(id -u)" != 0 ]; then \
	    echo "deps: need root to install: sudo apt-get install $$missing" >&2; exit 2; fi; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing

deps-check:
	@if [ -n "$(DEB_MISSING)" ]; then $(MAKE) --no-print-directory deps; fi

deps-test-check:
	@if [ -n "$(DEB_TEST_MISSING)" ]; then $(MAKE) --no-print-directory deps-test; fi
