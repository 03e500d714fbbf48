#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's main job: install what is missing, build, check the carrying task's net for deadlock, then run
# the two-robot carrying cell (paper section 4) in simulation with every device's simulation backend, with a
# tracer attached that records the run. Ends with the cell's summary: parts delivered, time per part, alarms.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

tools/setup.sh
echo "== building cellnet and the cell's device plugins (build/)"
tools/build.sh dev cellnet cellnet_web_page cellnet_vision cellnet_arm cellnet_mobile >/dev/null
cellnet=build/bin/cellnet
out=build/demo
mkdir -p "$out"

echo "== cellnet analyze nets/carrying.yaml --require deadlock-free,safe,contact-free (before anything moves)"
"$cellnet" analyze nets/carrying.yaml --quiet --require deadlock-free,safe,contact-free >"$out/analyze.txt"
head -4 "$out/analyze.txt"

echo "== cellnet run configs/carrying-sim.yaml --until-idle (the log: $out/run.log)"
"$cellnet" run configs/carrying-sim.yaml --until-idle >"$out/run.log" 2>&1 &
run=$!
tracer=
web=
cleanup() {
  [[ -n $tracer ]] && kill "$tracer" 2>/dev/null
  [[ -n $web ]] && kill "$web" 2>/dev/null
  kill "$run" 2>/dev/null || true
}
trap cleanup EXIT
# `status` answers exit 5 until the cell is up.
for _ in $(seq 1 200); do
  "$cellnet" status carrying >/dev/null 2>&1 && break
  kill -0 "$run" 2>/dev/null || break
  sleep 0.05
done
"$cellnet" trace carrying --record "$out/carrying.record" --chrome "$out/carrying.chrome.json" >"$out/trace.log" 2>&1 &
tracer=$!
# The live page while the cell runs (loopback only; any free port unless CELLNET_WEB_PORT names one).
"$cellnet" web carrying --port "${CELLNET_WEB_PORT:-0}" >"$out/web.log" 2>&1 &
web=$!
for _ in $(seq 1 100); do
  url=$(sed -n 's/^web: cell carrying at \(http[^ ]*\).*/\1/p' "$out/web.log")
  [[ -n $url ]] && { echo "== live page: $url (open it while the cell runs)"; break; }
  kill -0 "$web" 2>/dev/null || break
  sleep 0.05
done
status=0
wait "$run" || status=$?
wait "$tracer" || true
tracer=
kill "$web" 2>/dev/null || true
wait "$web" 2>/dev/null || true
web=
trap - EXIT
grep -E "^ *[0-9.]+  (ALARM|cell )" "$out/run.log" || true
grep "^summary:" "$out/run.log"
if ((status != 0)); then
  echo "== demo: the cell ended with exit $status; see $out/run.log" >&2
  exit "$status"
fi
delivered=$(sed -n 's/^summary: \([0-9]*\) parts delivered.*/\1/p' "$out/run.log")
alarms=$(sed -n 's/^summary: cell .*alarms: \([0-9]*\),.*/\1/p' "$out/run.log")
echo "== demo: ${delivered:-0} parts delivered, ${alarms:-?} alarms; trace written to $out/trace.log," \
  "record $out/carrying.record (cellnet replay), Chrome trace $out/carrying.chrome.json (Perfetto UI)"
echo "== try: $cellnet run configs/carrying-sim.yaml --until-idle --set world.parts=5"
