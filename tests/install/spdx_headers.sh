#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every source file the project tracks names its licence in an SPDX line near its top (a line that must come
# first, a shebang, `#compdef` or `<!doctype>`, may precede it), so a file copied out of the tree still says
# under which licence it came. Prints each file that lacks it and fails; skips (77) outside a git checkout.
set -euo pipefail
source_dir=$1
cd "$source_dir"
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { echo "not a git checkout: $source_dir"; exit 77; }
missing=0
while IFS= read -r file; do
  [[ -f "$file" ]] || continue
  if ! head -3 "$file" | grep -q 'SPDX-License-Identifier: Apache-2.0'; then
    echo "$file: no 'SPDX-License-Identifier: Apache-2.0' in its first three lines"
    missing=$((missing + 1))
  fi
done < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.in' '*.idl' '*.js' '*.mjs' '*.css' '*.html' '*.sh' '*.cmake' \
                         '*.service' 'CMakeLists.txt' '*/CMakeLists.txt' '.ci/run' 'tools/completion/*')
if ((missing > 0)); then
  echo "$missing file(s) without an SPDX line"
  exit 1
fi
echo "every tracked source file carries its SPDX line"
