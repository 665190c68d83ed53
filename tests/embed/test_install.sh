# test_install.sh: make install puts libeaw (static and shared, with a soname), eaw.h and eaw.pc
# where pkg-config finds them, and a host program builds against them alone and runs.
. "$ROOT/tests/lib.sh"
P=$TEST_TMP/prefix
# libeaw.so.MAJOR, and before 1.0 libeaw.so.0.MINOR (eaw.h: the ABI may change with the minor).
V=$(sed -n 's/^#define EAW_VERSION_STRING "\(.*\)"/\1/p' "$ROOT/src/eaw.h")
case $V in 0.*) SO=libeaw.so.${V%.*} ;; *) SO=libeaw.so.${V%%.*} ;; esac
make -s -C "$ROOT" install BUILD="$BUILD" PREFIX="$P" >make.log 2>&1 || { cat make.log; fail "make install"; finish; }
for f in lib/libeaw.a lib/libeaw.so lib/$SO include/eaw.h lib/pkgconfig/eaw.pc bin/eawdenoise \
         share/man/man1/eawdenoise.1; do
    [ -e "$P/$f" ] || fail "not installed: $f"
done
objdump -p "$P/lib/libeaw.so" | grep -q "SONAME *$SO\$" || fail "no soname $SO"
# The OpenImageIO/OpenColorIO module: installed, and found by the installed program alone.
[ -e "$P/lib/eaw/eaw-oiio.so" ] || fail "not installed: lib/eaw/eaw-oiio.so"
EAW_OIIO_MODULE= "$P/bin/eawdenoise" "$ROOT/tests/data/blender34_4spp.exr" -o inst.png -q &&
    [ -s inst.png ] || fail "the installed eawdenoise cannot write PNG (module not found)"
export PKG_CONFIG_PATH=$P/lib/pkgconfig
[ "$(pkg-config --modversion eaw)" = "$(sed -n 's/^#define EAW_VERSION_STRING "\(.*\)"/\1/p' "$ROOT/src/eaw.h")" ] ||
    fail "pkg-config --modversion eaw"
# Under the sanitizer build the library is instrumented: the host must link the runtime too.
SAN=$(printf '%s\n' ${CFLAGS_T:-} | grep '^-fsanitize' | tr '\n' ' ')
cp "$ROOT/tests/embed/example.c" .
cc -std=c11 -Wall -Wextra -o example_shared example.c $SAN $(pkg-config --cflags --libs eaw) -lm ||
    fail "example does not build against the shared library"
LD_LIBRARY_PATH=$P/lib ./example_shared || fail "shared example"
ldd ./example_shared | grep -q "$P/lib/$SO" 2>/dev/null ||
    LD_LIBRARY_PATH=$P/lib ldd ./example_shared | grep -q "$P/lib/$SO" || fail "not linked to the installed .so"
c++ -o example_static -x c example.c -x none $SAN $(pkg-config --static --cflags eaw) \
    "$P/lib/libeaw.a" $(pkg-config --static --libs-only-l --libs-only-other eaw | sed 's/-leaw//') -lm ||
    fail "example does not build against the static library"
./example_static || fail "static example"
make -s -C "$ROOT" uninstall BUILD="$BUILD" PREFIX="$P" >>make.log 2>&1 || fail "make uninstall"
left=$(find "$P" -type f | head -3)
[ -z "$left" ] || fail "uninstall left: $left"
finish
