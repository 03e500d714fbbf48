#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the page's browser tests (node --test FILE...) inside a network namespace of their own with only a loopback
# interface, so neither the page nor the browser can reach another host; where no namespace can be made (no user
# namespaces), runs them as they are: the tests then check every request the page made anyway.
set -euo pipefail
[[ -x /usr/bin/chromium ]] || { echo "browser tests skipped: /usr/bin/chromium is not installed (tools/setup.sh)"; exit 77; }
command -v node >/dev/null || { echo "browser tests skipped: node is not installed (tools/setup.sh)"; exit 77; }
modules="${CELLNET_SOURCE_DIR:?}/tools/web/node_modules/playwright-core"
[[ -d $modules ]] || { echo "browser tests skipped: $modules is missing (tools/setup.sh runs npm ci)"; exit 77; }
if [[ ${CELLNET_NETNS:-} != 1 ]] && unshare -rn true 2>/dev/null; then
  exec unshare -rn env CELLNET_NETNS=1 bash -c 'ip link set lo up && exec "$0" "$@"' "$0" "$@"
fi
[[ ${CELLNET_NETNS:-} == 1 ]] || echo "browser tests: no network namespace here; checking the page's requests instead"
exec node --test --test-concurrency=1 "$@"
