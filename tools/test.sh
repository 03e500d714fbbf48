#!/usr/bin/env bash
# Installs what is missing, builds the main, sanitizer and fuzz trees, and runs every test with ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
start=$(date +%s)

tools/setup.sh

echo "== main tree (build/)"
tools/build.sh dev
ctest --preset dev -j "$(nproc)"

echo "== ASan + UBSan tree (build/asan/)"
tools/build.sh asan-ubsan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan-ubsan -j "$(nproc)"

echo "== fuzz tree (build/fuzz/)"
tools/build.sh fuzz
ctest --preset fuzz -j "$(nproc)"

echo "test.sh: all trees passed in $(( $(date +%s) - start )) s"
