#!/usr/bin/env bash
# The first ```cpp block of README.md must be examples/readme_example.cpp, verbatim.
set -euo pipefail
readme=$1 example=$2
block=$(awk '/^```cpp$/{f=1; next} f && /^```$/{exit} f' "$readme")
if [[ "$block" != "$(cat "$example")" ]]; then
  echo "README.md's first C++ block differs from $example:"
  diff <(echo "$block") "$example" || true
  exit 1
fi
echo "README example is examples/readme_example.cpp"
