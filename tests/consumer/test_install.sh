#!/usr/bin/env bash
# Installs the build tree to a temporary prefix, then configures, builds and runs a consumer
# project that finds it with find_package(wrinkle).
set -euo pipefail
src=$1 build=$2 consumer=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
test -f "$tmp/prefix/lib/cmake/wrinkle/wrinkleConfigVersion.cmake"
cmake -S "$consumer" -B "$tmp/build" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" >/dev/null
out=$("$tmp/build/consumer")
echo "consumer printed: $out"
[[ $out == *torus ]]
