#!/usr/bin/env bash
# The link check must catch what it is for: a copy of the surface layer's library with one
# object added that uses the texture layer (tests/planted_upward_use.cpp) fails the check, which
# names that object and the symbol.
#   check_links_planted.sh PLANTED_OBJECT core=… surface=… bump=… texture=… …
set -euo pipefail
here=$(dirname "$0")
planted=$1; shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=()
for arg in "$@"; do
  name=${arg%%=*} lib=${arg#*=}
  if [[ $name == surface ]]; then
    [[ $lib == *.a ]] || { echo "check_links_planted.sh: needs static layer libraries"; exit 2; }
    cp "$lib" "$tmp/libwrinkle_surface.a"
    cp "$planted" "$tmp/planted_upward_use.cpp.o"
    ar rs "$tmp/libwrinkle_surface.a" "$tmp/planted_upward_use.cpp.o" 2>/dev/null
    lib=$tmp/libwrinkle_surface.a
  fi
  args+=("$name=$lib")
done
if out=$(bash "$here/check_links.sh" "${args[@]}"); then
  echo "FAIL: the planted upward use passed the check"; exit 1
fi
echo "$out"
grep -q "^planted_upward_use.cpp.o: surface uses wrinkle::texture::Image::Image(int, int, int), defined in texture" <<<"$out"
echo "ok: the planted upward use is caught"
