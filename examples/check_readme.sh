#!/usr/bin/env bash
# The first ```cpp block of README.md must be examples/readme_example.cpp, verbatim, and with the
# example's program given, what it prints must be what the README says it prints
# ("It prints `…`").
#   check_readme.sh README EXAMPLE_SOURCE [EXAMPLE_PROGRAM]
set -euo pipefail
readme=$1 example=$2 program=${3:-}
block=$(awk '/^```cpp$/{f=1; next} f && /^```$/{exit} f' "$readme")
if [[ "$block" != "$(cat "$example")" ]]; then
  echo "README.md's first C++ block differs from $example:"
  diff <(echo "$block") "$example" || true
  exit 1
fi
echo "README example is examples/readme_example.cpp"
if [[ -n $program ]]; then
  said=$(grep -oE 'It prints `[^`]+`' "$readme" | head -1 | sed -E 's/^It prints `(.*)`$/\1/')
  printed=$("$program")
  if [[ "$said" != "$printed" ]]; then
    echo "README.md says the example prints '$said'; it prints '$printed'"
    exit 1
  fi
  echo "and it prints what the README says: $printed"
fi
