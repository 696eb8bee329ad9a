#!/usr/bin/env bash
# The layers link only downward (issue 16): no layer's object files use a symbol that only a
# layer above defines. Arguments: the layer libraries, bottom up, each as NAME=PATH
# (static archives or shared libraries). Prints each upward use as
# "object: layer uses symbol, defined in layer" and fails.
#   check_links.sh core=libwrinkle_core.a surface=libwrinkle_surface.a …
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: check_links.sh NAME=LIBRARY … (bottom layer first)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
names=()
for arg in "$@"; do
  name=${arg%%=*} lib=${arg#*=}
  [[ -f $lib ]] || { echo "check_links.sh: $lib: no such library" >&2; exit 2; }
  names+=("$name")
  nm_flags=(); [[ $lib == *.so* ]] && nm_flags=(-D)
  # Defined symbols (text, data, bss, read-only, weak, unique): one per line.
  nm "${nm_flags[@]}" --defined-only "$lib" 2>/dev/null | awk 'NF>=3 {print $3}' | sort -u >"$tmp/$name.def"
  # Undefined symbols with the object that uses them: "object symbol".
  nm "${nm_flags[@]}" -A --undefined-only "$lib" 2>/dev/null |
    awk '{obj=$1; sub(/:$/, "", obj); n=split(obj, parts, ":"); print parts[n], $NF}' |
    sort -u >"$tmp/$name.undef"
done
fail=0
for i in "${!names[@]}"; do
  low=()  # what this layer may use: its own symbols and those of every layer below
  for j in $(seq 0 "$i"); do low+=("$tmp/${names[$j]}.def"); done
  sort -u "${low[@]}" >"$tmp/low"
  for k in $(seq $((i + 1)) $((${#names[@]} - 1))); do
    # symbols of an upper layer that this layer uses and cannot get from itself or below
    while read -r obj sym; do
      if ! grep -qxF -- "$sym" "$tmp/low"; then
        echo "$obj: ${names[$i]} uses $(c++filt -- "$sym"), defined in ${names[$k]} (layers: ${names[*]}; link only downward)"
        fail=1
      fi
    done < <(awk 'NR==FNR {up[$1]=1; next} ($2 in up)' "$tmp/${names[$k]}.def" "$tmp/${names[$i]}.undef")
  done
done
[[ $fail == 0 ]] && echo "ok: no layer among ${names[*]} uses a symbol of a layer above it"
exit $fail
