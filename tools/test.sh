#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what is missing, builds the main, sanitizer and fuzz trees, and runs every test with ctest.
#   tools/test.sh           every tree, soak tests left out (ctest label soak: a thousand reloads, a hundred kills)
#   tools/test.sh --soak    the same, then the soak tests (in the sanitizer tree also the split carrying cell)
set -euo pipefail
soak=0
for arg in "$@"; do
  case "$arg" in
    --soak) soak=1 ;;
    -h|--help) sed -n '3,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown argument '$arg' (--soak)" >&2; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
start=$(date +%s)

tools/setup.sh

echo "== main tree (build/)"
tools/build.sh dev
ctest --preset dev -j "$(nproc)" -LE soak

echo "== ASan + UBSan tree (build/asan/)"
tools/build.sh asan-ubsan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan-ubsan -j "$(nproc)" -LE soak

echo "== fuzz tree (build/fuzz/)"
tools/build.sh fuzz
ctest --preset fuzz -j "$(nproc)"

if ((soak)); then
  echo "== soak tests (build/, build/asan/)"
  ctest --preset dev -L soak
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --preset asan-ubsan -L soak
fi

echo "test.sh: all trees passed in $(( $(date +%s) - start )) s"
