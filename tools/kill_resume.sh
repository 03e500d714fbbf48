#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The long kill tests of journal and resume (issue 7): SIGKILL the supervisor at N random points in all
# (default 100), resuming each time, task run after task run, and check that every resume restores exactly
# the journaled marking, that each command runs once, and that every part of the carrying cell is delivered
# once. Two cells, every device in its own process:
#   relay     a multi-step scripted cell (about 2 minutes for 100 kills)
#   carrying  configs/carrying-sim-process.yaml: real vision, arm and mobile plugins (about 10 minutes)
# Needs the dev tree (build/).
#   tools/kill_resume.sh [N] [relay|carrying|both]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
points=${1:-100}
which=${2:-both}
case "$which" in
  relay) filter='CliResume.KilledSupervisorIsResumedAtRandomPointsAndEveryCommandRunsOnce' ;;
  carrying) filter='CliResume.KilledSupervisorOfTheCarryingCellResumesAndEveryPartIsDeliveredOnce' ;;
  both) filter='CliResume.KilledSupervisor*' ;;
  *) echo "kill_resume.sh: unknown cell '$which' (relay, carrying, both)" >&2; exit 2 ;;
esac
tools/build.sh dev cellnet cellnet_timer cellnet_scripted cellnet_vision cellnet_arm cellnet_mobile test_cli >/dev/null
CELLNET_KILL_POINTS=$points exec build/bin/test_cli --gtest_filter="$filter"
