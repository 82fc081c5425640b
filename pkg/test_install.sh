#!/bin/bash
# test_install.sh MAKE WORKDIR - what a user of an installed GADPP does,
# checked end to end (make test-install):
#  1. make install into WORKDIR/root (DESTDIR) with PREFIX=/usr/local;
#  2. pkg/example/plan_demo.c built through pkg-config (shared library:
#     NEEDED libgadpp.so.MAJOR) and run, also compiled as C++;
#  3. the same program through find_package(gadpp) with CMake (gadpp::gadpp
#     and gadpp::gadpp_static) and run;
#  4. the Cortex-M4F archive through gadpp-cortex-m4.pc, linked for the target;
#  5. an object compiled against another configuration's config.h must not
#     link (the guard symbol), and defining GADPP_DOUBLE against this one is
#     a compile error;
#  6. make uninstall leaves no file behind.
set -eu
make=$1 work=$(realpath -m "$2")
root=$work/root prefix=/usr/local
rm -rf "$work"; mkdir -p "$work"
fail() { echo "test-install: FAILED: $*" >&2; exit 1; }

$make --no-print-directory install DESTDIR="$root" PREFIX=$prefix > "$work/install.log" 2>&1 \
    || { tail -n 20 "$work/install.log"; fail "make install"; }
for f in include/gadpp/gadpp.h include/gadpp/config.h lib/libgadpp.a lib/libgadpp.so \
         lib/pkgconfig/gadpp.pc lib/pkgconfig/gadpp-cortex-m4.pc lib/cmake/gadpp/gadppConfig.cmake \
         lib/cmake/gadpp/gadppConfigVersion.cmake lib/gadpp/cortex-m4/libgadpp.a bin/gadpp-plan \
         share/doc/gadpp/LICENSE; do
    [ -e "$root$prefix/$f" ] || fail "install wrote no $prefix/$f"
done
[ ! -e "$root$prefix/include/gadpp/planner_ga.h" ] || fail "the private planner_ga.h was installed"
soname=$(readelf -d "$root$prefix/lib/libgadpp.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
echo "test-install: libgadpp.so SONAME $soname -> $(readlink "$root$prefix/lib/libgadpp.so.${soname##*.so.}")"
[[ $soname == libgadpp.so.[0-9]* ]] || fail "SONAME is '$soname'"

# 2. pkg-config, as a user with the DESTDIR as sysroot.
export PKG_CONFIG_SYSROOT_DIR=$root PKG_CONFIG_PATH=$root$prefix/lib/pkgconfig PKG_CONFIG_LIBDIR=
pc_licence=$(grep '^License:' "$root$prefix/lib/pkgconfig/gadpp.pc")
[ "$pc_licence" = "License: BSD-3-Clause" ] || fail "gadpp.pc says '$pc_licence'"
echo "test-install: pkg-config gadpp $(pkg-config --modversion gadpp): $(pkg-config --cflags --libs gadpp)"
# shellcheck disable=SC2046
gcc -std=c99 -Wall -Wextra -Werror -o "$work/plan_demo_pc" pkg/example/plan_demo.c $(pkg-config --cflags --libs gadpp) \
    || fail "plan_demo through pkg-config did not build"
readelf -d "$work/plan_demo_pc" | grep -q "NEEDED.*\[$soname\]" || fail "plan_demo does not need $soname"
LD_LIBRARY_PATH=$root$prefix/lib "$work/plan_demo_pc" || fail "plan_demo (pkg-config) exited $?"

# 2b. The same program as C++: links only if every header has its extern "C".
# shellcheck disable=SC2046
g++ -std=c++17 -Wall -Wextra -Werror -x c++ -o "$work/plan_demo_cxx" pkg/example/plan_demo.c -x none \
    $(pkg-config --cflags --libs gadpp) || fail "plan_demo as C++ did not build (extern \"C\"?)"
LD_LIBRARY_PATH=$root$prefix/lib "$work/plan_demo_cxx" > /dev/null || fail "plan_demo (C++) exited $?"
echo "test-install: plan_demo also builds and runs as C++"

# 3. CMake, find_package(gadpp).
cmake -S pkg/example -B "$work/cmake" -DCMAKE_PREFIX_PATH="$root$prefix" > "$work/cmake.log" 2>&1 \
    || { cat "$work/cmake.log"; fail "cmake configure"; }
grep -- "-- gadpp" "$work/cmake.log"
cmake --build "$work/cmake" > "$work/cmake-build.log" 2>&1 || { cat "$work/cmake-build.log"; fail "cmake build"; }
"$work/cmake/plan_demo" || fail "plan_demo (CMake, shared) exited $?"
"$work/cmake/plan_demo_static" || fail "plan_demo (CMake, static) exited $?"
sed 's/find_package(gadpp 0.1 REQUIRED)/find_package(gadpp 9.0 REQUIRED)/' pkg/example/CMakeLists.txt > "$work/CMakeLists.v9"
mkdir -p "$work/v9"; cp "$work/CMakeLists.v9" "$work/v9/CMakeLists.txt"; cp pkg/example/plan_demo.c "$work/v9/"
if cmake -S "$work/v9" -B "$work/v9/build" -DCMAKE_PREFIX_PATH="$root$prefix" > "$work/v9.log" 2>&1; then
    fail "find_package(gadpp 9.0) accepted version $(pkg-config --modversion gadpp)"
fi

# 4. Cortex-M4F: the archive and its config through gadpp-cortex-m4.pc.
# shellcheck disable=SC2046
arm-none-eabi-gcc -std=c99 -Wall -Werror -Os $(pkg-config --cflags gadpp-cortex-m4) -ffunction-sections \
    -o "$work/plan_demo_m4.elf" pkg/example/plan_demo.c $(pkg-config --libs gadpp-cortex-m4) \
    --specs=nosys.specs -Wl,--gc-sections > "$work/m4.log" 2>&1 || { cat "$work/m4.log"; fail "Cortex-M4F link"; }
arm-none-eabi-nm "$work/plan_demo_m4.elf" | grep -q ' T gadpp_plan$' || fail "plan_demo_m4.elf has no gadpp_plan"
echo "test-install: plan_demo for Cortex-M4F links ($(pkg-config --cflags gadpp-cortex-m4 | grep -o 'mcpu=[^ ]*'))"

# 5. Mismatches: the other real type's config.h ahead of the installed one.
other=double; grep -q 'GADPP_CONFIG_DOUBLE 1' "$root$prefix/include/gadpp/config.h" && other=float
ctrl=$(sed -n 's/#define GADPP_CONFIG_PLAN_MAX_CTRL //p' "$root$prefix/include/gadpp/config.h")
ver=$(pkg-config --modversion gadpp)
lib/gen_config.sh "$work/other/gadpp/config.h" $other "$ctrl" "$ver"
# shellcheck disable=SC2046
if gcc -std=c99 -o "$work/mismatch" -I"$work/other" pkg/example/plan_demo.c $(pkg-config --cflags --libs gadpp) \
       > "$work/mismatch.log" 2>&1; then
    fail "a program compiled for $other linked against the $( [ $other = double ] && echo float || echo double) library"
fi
grep -q "undefined reference to .gadpp_config_${other}_ctrl$ctrl" "$work/mismatch.log" \
    || { cat "$work/mismatch.log"; fail "the mismatch failed, but not on the guard symbol"; }
echo "test-install: compiled for $other, linked against this library: $(grep -o "undefined reference to .gadpp_config_[a-z0-9_]*." "$work/mismatch.log" | head -n 1)"
same=float; grep -q 'GADPP_CONFIG_DOUBLE 1' "$root$prefix/include/gadpp/config.h" && same=double
lib/gen_config.sh "$work/other2/gadpp/config.h" $same 64 "$ver"
# shellcheck disable=SC2046
if gcc -std=c99 -o "$work/mismatch2" -I"$work/other2" pkg/example/plan_demo.c $(pkg-config --cflags --libs gadpp) \
       > "$work/mismatch2.log" 2>&1; then
    fail "a program compiled with GADPP_PLAN_MAX_CTRL 64 linked against the library's $ctrl"
fi
grep -q "undefined reference to .gadpp_config_${same}_ctrl64" "$work/mismatch2.log" \
    || { cat "$work/mismatch2.log"; fail "the capacity mismatch failed, but not on the guard symbol"; }
def=-DGADPP_DOUBLE; [ $other = float ] && def=-DGADPP_PLAN_MAX_CTRL=1
# shellcheck disable=SC2046
if gcc -std=c99 $def -c -o "$work/def.o" pkg/example/plan_demo.c $(pkg-config --cflags gadpp) > "$work/def.log" 2>&1; then
    fail "$def against the installed config.h compiled"
fi
grep -q "#error" "$work/def.log" || { cat "$work/def.log"; fail "$def failed, but not on config.h's #error"; }

# 6. uninstall.
$make --no-print-directory uninstall DESTDIR="$root" PREFIX=$prefix > "$work/uninstall.log" 2>&1 || fail "make uninstall"
left=$(find "$root" -type f -o -type l)
[ -z "$left" ] || fail "uninstall left: $left"
echo "test-install: ok (install, pkg-config, CMake shared and static, Cortex-M4F, mismatch guards, uninstall)"
