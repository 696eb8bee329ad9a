#!/usr/bin/env bash
# wrinkle/wrinkle.hpp is "the whole public API in one include": every header under include/wrinkle
# must be reached from it, directly or through another. (simd_math.hpp was not: a program that
# called wrinkle::simd::sincos_turns after including only wrinkle.hpp did not compile.)
#   check_umbrella.sh CXX INCLUDE_DIR [OTHER_INCLUDE_DIR …]
set -euo pipefail
cxx=$1 inc=$(realpath "$2")
shift 2
flags=(-std=c++20 -I"$inc")
for d in "$@"; do flags+=(-I"$d"); done
deps=$("$cxx" "${flags[@]}" -MM -x c++ "$inc/wrinkle/wrinkle.hpp" | tr -d '\\' | tr ' ' '\n')
fail=0
while IFS= read -r h; do
  if ! grep -qxF "$inc/$h" <<<"$deps"; then
    echo "FAIL: wrinkle/wrinkle.hpp does not reach $h"
    fail=1
  fi
done < <(cd "$inc" && find wrinkle -name '*.hpp' | sort)
[[ $fail == 0 ]] && echo "ok: wrinkle/wrinkle.hpp reaches all $(cd "$inc" && find wrinkle -name '*.hpp' | wc -l) public headers"
exit $fail
