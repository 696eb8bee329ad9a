#!/usr/bin/env bash
# The layers include only downward (issue 16): core → surface → bump → texture → raster → scene.
# Every quoted #include of a file in include/wrinkle/<layer>/ or src/<layer>/ (detail/ too) must
# name a file of its own layer or of one below. Prints each upward include as file:line and
# fails; apps/, python/, tests/, examples/, bench/ and fuzz/ sit on top and may include anything.
#   check_layers.sh SOURCE_DIR
set -euo pipefail
cd "$1"
layers=(core surface bump texture raster scene)
rank() { local i; for i in "${!layers[@]}"; do [[ ${layers[$i]} == "$1" ]] && { echo "$i"; return; }; done; echo -1; }
# The layer a path belongs to: wrinkle/<layer>/…, include/wrinkle/<layer>/…, src/<layer>/….
layer_of() {
  local p=$1
  p=${p#include/}; p=${p#wrinkle/}; p=${p#src/}
  echo "${p%%/*}"
}
fail=0
while IFS= read -r file; do
  from=$(layer_of "$file")
  r_from=$(rank "$from")
  [[ $r_from -lt 0 ]] && continue
  dir=$(dirname "$file")
  while IFS=: read -r line text; do
    target=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"([^"]+)".*/\1/' <<<"$text")
    if [[ $target == wrinkle/* ]]; then
      to=$(layer_of "$target")
    else  # relative to the including file
      resolved=$(realpath -m --relative-to=. "$dir/$target")
      to=$(layer_of "$resolved")
    fi
    r_to=$(rank "$to")
    if [[ $r_to -gt $r_from ]]; then
      echo "$file:$line: $from includes $target, a $to file (layers: ${layers[*]}; include only downward)"
      fail=1
    fi
  done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$file" || true)
done < <(find include/wrinkle src -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) | sort)
[[ $fail == 0 ]] && echo "ok: every include in include/wrinkle and src points to its own layer or below"
exit $fail
