#!/usr/bin/env bash
# The layer check must catch what it is for: on a copy of include/ and src/ with one upward
# include planted (surface → raster), check_layers.sh fails and names the file and line.
set -euo pipefail
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$src/include" "$src/src" "$tmp/"
file=src/surface/frame.cpp
sed -i '0,/^#include/s//#include "wrinkle\/raster\/renderer.hpp"\n#include/' "$tmp/$file"
line=$(grep -n 'wrinkle/raster/renderer.hpp' "$tmp/$file" | cut -d: -f1)
if out=$(bash "$src/tests/check_layers.sh" "$tmp"); then
  echo "FAIL: the planted upward include passed the check"; exit 1
fi
echo "$out"
grep -q "^$file:$line: surface includes wrinkle/raster/renderer.hpp" <<<"$out"
echo "ok: the planted include is caught at $file:$line"
