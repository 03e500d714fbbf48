#!/usr/bin/env bash
# The README's main job: install what is missing, build, then play the two-robot carrying task
# (paper section 4) as a token game with scripted device statuses, showing each part cycle.
# (When the device plugins land, this runs the simulated cell instead: see the runtime and devices issues.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

tools/setup.sh
echo "== building cellnet (build/)"
tools/build.sh dev cellnet >/dev/null
cellnet=build/bin/cellnet

echo "== cellnet check nets/carrying.yaml"
"$cellnet" check nets/carrying.yaml

echo "== cellnet sim nets/carrying.yaml --signals nets/carrying.signals"
trace=$(mktemp)
trap 'rm -f "$trace"' EXIT
"$cellnet" sim nets/carrying.yaml --signals nets/carrying.signals | tee "$trace"
delivered=$(grep -c ' fire  *part_delivered ' "$trace" || true)
echo "== demo: $delivered parts delivered (one 'part_delivered' firing per part cycle);" \
  "the net ends with both robots home, waiting for the next start"

echo "== done. Draw the net with: $cellnet export nets/carrying.yaml --to dot | dot -Tsvg > carrying.svg"
