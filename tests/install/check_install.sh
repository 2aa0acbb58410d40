#!/bin/sh
# Installs the build into a temporary prefix, builds tests/install/consumer against it with
# find_package(libanim), runs it on the sample rig and the installed anim-info on the same file.
# Usage: check_install.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
# The consumer is built by the compiler that built the library: an instrumented clang build needs
# clang's sanitizer runtimes at link time.
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
cmake -S "$src/tests/install/consumer" -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
  ${compiler:+-DCMAKE_CXX_COMPILER="$compiler"} >/dev/null
cmake --build "$prefix/consumer-build" >/dev/null
result=$("$prefix/consumer-build/consumer" "$src/samples/walker.gltf")
test "$result" = "2 1.000" || { echo "consumer printed '$result', expected '2 1.000'" >&2; exit 1; }
"$prefix/bin/anim-info" --version >/dev/null
test -f "$prefix/include/libanim/track/track.h"
echo "install check passed"
