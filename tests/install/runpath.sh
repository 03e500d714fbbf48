#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# No program or library of the build tree looks for libraries in the working directory: every RUNPATH/RPATH
# entry is absolute or starts at $ORIGIN (an empty entry is the working directory to the loader), and
# `cellnet --version` run in a folder holding a broken libexpat.so.1 still runs.
set -euo pipefail
build_dir=$1
scratch=$2
bad=0
checked=0
for file in "$build_dir"/bin/* "$build_dir"/lib/*.so; do
  [[ -f "$file" ]] || continue
  head -c 4 "$file" | grep -q $'\x7fELF' || continue
  paths=$(readelf -d "$file" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
  checked=$((checked + 1))
  [[ -z "$paths" ]] && continue
  if [[ "$paths" == :* || "$paths" == *: || "$paths" == *::* ]]; then
    echo "$file: RUNPATH [$paths] has an empty entry (the working directory)"
    bad=$((bad + 1))
    continue
  fi
  IFS=':' read -r -a entries <<<"$paths"
  for entry in "${entries[@]}"; do
    [[ "$entry" == /* || "$entry" == '$ORIGIN'* ]] && continue
    echo "$file: RUNPATH entry '$entry' is relative to the working directory"
    bad=$((bad + 1))
  done
done
rm -rf "$scratch"
mkdir -p "$scratch"
# Not a library: a loader that looked here would fail to load it and cellnet would not start.
echo "not a library" >"$scratch/libexpat.so.1"
if ! (cd "$scratch" && "$build_dir/bin/cellnet" --version >/dev/null 2>"$scratch/err"); then
  echo "cellnet --version failed in a folder holding a libexpat.so.1: $(cat "$scratch/err")"
  bad=$((bad + 1))
fi
if ((bad > 0)); then
  echo "$bad problem(s) in $checked files"
  exit 1
fi
echo "$checked files: no RUNPATH reaches the working directory"
