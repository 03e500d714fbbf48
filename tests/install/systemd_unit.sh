#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The unit template cellnet@.service as systemd reads it: `systemd-analyze verify` (no systemd need run) on an
# instance of it whose ExecStart names this build's binary, and the settings README.md promises.
# Usage: systemd_unit.sh BUILD_DIR SOURCE_DIR WORK_DIR   (exit 77, skipped, without systemd-analyze)
set -euo pipefail
build_dir=$1
source_dir=$2
work=$3
command -v systemd-analyze >/dev/null || { echo "systemd-analyze is not installed (Debian: systemd)"; exit 77; }
unit=$source_dir/tools/systemd/cellnet@.service
for line in Type=notify WatchdogSec=10 Restart=on-failure "ExecStart=/usr/bin/cellnet run /etc/cellnet/%i.yaml --resume-or-fresh"; do
  grep -qxF "$line" "$unit" || { echo "cellnet@.service lacks: $line"; exit 1; }
done
rm -rf "$work"
mkdir -p "$work"
# The installed binary is /usr/bin/cellnet; verify checks that ExecStart's program exists, so it names ours.
sed "s|/usr/bin/cellnet|$build_dir/bin/cellnet|" "$unit" >"$work/cellnet@demo.service"
out=$(systemd-analyze verify --man=no "$work/cellnet@demo.service" 2>&1) || { echo "$out"; exit 1; }
# verify exits 0 on settings it ignores (a misspelt value); any word from it is a fault of the unit.
[[ -z $out ]] || { echo "$out"; exit 1; }
"$build_dir/bin/cellnet" run --help | grep -q -- --resume-or-fresh || { echo "cellnet run has no --resume-or-fresh"; exit 1; }
echo "cellnet@.service verifies"
