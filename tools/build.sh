#!/usr/bin/env bash
# Configures (once) and builds one tree of CMakePresets.json: tools/build.sh [dev|asan-ubsan|fuzz|release] [target...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
preset=${1:-dev}
(($# > 0)) && shift
case "$preset" in
  dev) tree=build ;;
  asan-ubsan) tree=build/asan ;;
  fuzz) tree=build/fuzz ;;
  release) tree=build/release ;;
  *) echo "build.sh: unknown preset '$preset' (dev, asan-ubsan, fuzz, release)" >&2; exit 2 ;;
esac
if [[ ! -f "$tree/CMakeCache.txt" ]]; then
  cmake --preset "$preset" -G Ninja >/dev/null
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$tree" -j "$(nproc)" "${targets[@]}"
