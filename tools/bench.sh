#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the main tree and runs every benchmark binary, one JSON file per binary under build/bench/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
tools/setup.sh
tools/build.sh dev
mkdir -p build/bench
# BM_PingPong/iceoryx needs iceoryx's RouDi daemon, global to the machine: start one if none runs, stop it after.
roudi_pid=""
if command -v iox-roudi >/dev/null && ! pgrep -x iox-roudi >/dev/null; then
  iox-roudi >build/bench/iox-roudi.log 2>&1 &
  roudi_pid=$!
  trap 'kill "$roudi_pid" 2>/dev/null; wait "$roudi_pid" 2>/dev/null' EXIT
  sleep 1
fi
shopt -s nullglob
ran=0
for bin in build/bin/bench_*; do
  name=$(basename "$bin")
  echo "== $name"
  "$bin" --benchmark_format=console --benchmark_out="build/bench/$name.json" --benchmark_out_format=json "$@"
  ran=$((ran + 1))
done
echo "bench.sh: $ran binaries, JSON in build/bench/"
