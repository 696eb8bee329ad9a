#!/usr/bin/env bash
# Installs a build tree to a temporary prefix, then configures, builds and runs a consumer
# project that finds it with find_package(wrinkle).
#   test_install.sh BUILD CONSUMER           the suite's build tree, every target built
#   test_install.sh BUILD CONSUMER partial   a tree in which only the CLI is built (what
#                                            scripts/demo builds; no Python module): install
#                                            must work (issue 15.15). scripts/test runs it
#                                            between building the CLI and building the rest.
set -euo pipefail
build=$1 consumer=$2 mode=${3:-full}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [[ $mode == partial ]] && find "$build/python" -maxdepth 1 -name 'wrinkle*.so' 2>/dev/null | grep -q .; then
  echo "test_install.sh: $build has the Python module built: not a partial build" >&2
  exit 1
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
