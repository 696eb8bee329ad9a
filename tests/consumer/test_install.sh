#!/usr/bin/env bash
# Installs a build tree to a temporary prefix, then configures, builds and runs a consumer
# project that finds it with find_package(wrinkle).
#   test_install.sh SRC BUILD CONSUMER           the suite's build tree, every target built
#   test_install.sh SRC - CONSUMER partial       a fresh build of only what scripts/demo builds
#                                                (the CLI; no Python module): install must work
set -euo pipefail
src=$1 build=$2 consumer=$3 mode=${4:-full}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [[ $mode == partial ]]; then
  # Issue 15.15: `cmake --install` after scripts/demo failed on the Python module the demo never
  # built. -O0 without debug information keeps this build short (148 s with -g on 2 cores);
  # the targets are the demo's minus the gallery.
  build=$tmp/partial
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0 \
    -DWRINKLE_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" --target wrinkle_cli >/dev/null
fi
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
test -f "$tmp/prefix/lib/cmake/wrinkle/wrinkleConfigVersion.cmake"
test -x "$tmp/prefix/bin/wrinkle"
if [[ $mode == partial ]]; then
  ! find "$tmp/prefix" -name 'wrinkle*.so' | grep -q .      # nothing pretends to be installed
  grep -q "the Python module was not built" "$tmp/install.log"  # and the install says so
fi
cmake -S "$consumer" -B "$tmp/build" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" >/dev/null
out=$("$tmp/build/consumer")
echo "consumer printed: $out"
[[ $out == *torus ]]
