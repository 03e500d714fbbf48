#!/usr/bin/env bash
# Builds the main tree and runs every benchmark binary, one JSON file per binary under build/bench/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
tools/setup.sh
tools/build.sh dev
mkdir -p build/bench
shopt -s nullglob
ran=0
for bin in build/bin/bench_*; do
  name=$(basename "$bin")
  echo "== $name"
  "$bin" --benchmark_format=console --benchmark_out="build/bench/$name.json" --benchmark_out_format=json "$@"
  ran=$((ran + 1))
done
echo "bench.sh: $ran binaries, JSON in build/bench/"
