#!/usr/bin/env bash
# The long kill test of journal and resume: SIGKILLs the supervisor of a multi-step cell (every device in its
# own process) at N random points (default 100), resuming each time, and checks that every resume restores
# exactly the journaled marking and that each command of the task runs once. Needs the dev tree (build/).
#   tools/kill_resume.sh [N]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
tools/build.sh dev cellnet cellnet_timer cellnet_scripted test_cli >/dev/null
CELLNET_KILL_POINTS=${1:-100} exec build/bin/test_cli \
  --gtest_filter='CliResume.KilledSupervisorIsResumedAtRandomPointsAndEveryCommandRunsOnce'
