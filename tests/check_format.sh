#!/usr/bin/env bash
# clang-format reports no change (issue 16): every C++ file of the repository is formatted by
# the house .clang-format. examples/readme_example.cpp is left as written: it is the README's
# ten-line example, and its lines are wider than the column limit by design.
set -euo pipefail
cd "$1"
cf=$(command -v clang-format-14 || command -v clang-format)
files=$( (git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find include src apps python tests examples bench fuzz -name '*.[ch]pp') |
  grep -v '^examples/readme_example.cpp$')
# shellcheck disable=SC2086
if ! out=$("$cf" --dry-run --Werror $files 2>&1); then
  echo "$out" | grep -E '^[^ ]+:[0-9]+:[0-9]+: ' | cut -d: -f1 | sort -u | sed 's/^/not formatted: /'
  echo "FAIL: run $cf -i on the files above"
  exit 1
fi
echo "ok: $(echo $files | wc -w) files formatted"
