#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs a consumer
# project that finds it with find_package(uvtrack). The consumer must not see the source tree's
# data, so UVTRACK_DATA_DIR points at the installed share folder. Arguments: build folder, source
# folder, and optionally the producer's C++ compiler, CMAKE_CXX_FLAGS and CMAKE_EXE_LINKER_FLAGS
# (the consumer must be built as the library was, e.g. with the same -fsanitize options).
set -euo pipefail
build_dir="$1"
src_dir="$2"
cxx="${3:-c++}"
cxx_flags="${4:-}"
link_flags="${5:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src_dir/tests/package/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$link_flags" > "$work/configure.log"
cmake --build "$work/build" -j 2 > "$work/build.log"
UVTRACK_DATA_DIR="$work/prefix/share/uvtrack" "$work/build/consumer"
test -x "$work/prefix/bin/uvtrack"
"$work/prefix/bin/uvtrack" list vehicles | grep -q bluerov2_heavy
echo "package consumer: ok"
