#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Configures (once) and builds one tree of CMakePresets.json: tools/build.sh [dev|asan-ubsan|fuzz|release] [target...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# Paths relative to the checkout, so every clone (CI's too) shares the compiler cache.
export CCACHE_BASEDIR="$root"
# -g would otherwise put the build directory's absolute path into every hash.
export CCACHE_NOHASHDIR=1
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
