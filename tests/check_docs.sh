#!/usr/bin/env bash
# The repository is self-contained (issue 15.16): no file refers to documents outside it,
# every "docs/MATH.md §N" citation names a section that docs/MATH.md has, and the license is
# there and named in the README.
set -euo pipefail
cd "$1"
fail=0
files=$(git ls-files 2>/dev/null || find . -type f -not -path './build/*' -not -path './.git/*')
# A document one folder up (the workplace's notes: DESIGN.md, MATH.md, …) or an absolute path
# of this machine is not in a clone. ([k] keeps this line from matching itself.)
# shellcheck disable=SC2086
if grep -nE '\.\./[A-Za-z_-]+/[A-Z][A-Z_]*\.md|/wor[k]/' $files; then
  echo "FAIL: the lines above refer to files outside the repository"; fail=1
fi
[[ -f docs/MATH.md ]] || { echo "FAIL: docs/MATH.md is missing"; exit 1; }
# shellcheck disable=SC2086
for ref in $(grep -ohE 'MATH\.md §[0-9]+(\.[0-9]+)?' $files | sed 's/.*§//' | sort -u); do
  if [[ $ref == *.* ]]; then pattern="^### ${ref} "; else pattern="^## ${ref}\. "; fi
  if ! grep -qE "$pattern" docs/MATH.md; then echo "FAIL: docs/MATH.md has no section $ref"; fail=1; fi
done
# A license, and the README says which (issue 15.17).
if ! head -1 LICENSE 2>/dev/null | grep -q "MIT License"; then echo "FAIL: LICENSE is missing or not the MIT license"; fail=1; fi
if ! grep -q "MIT license" README.md; then echo "FAIL: README.md does not say what wrinkle is licensed under"; fail=1; fi
[[ $fail == 0 ]] && echo "ok: self-contained; every docs/MATH.md section cited exists"
exit $fail
