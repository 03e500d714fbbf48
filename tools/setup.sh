#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages cellnet needs, only those that are missing, so a second run costs nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  clang libclang-rt-14-dev
  libeigen3-dev libboost-dev libspdlog-dev libopencv-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libiceoryx-posh-dev iceoryx
  liblttng-ust-dev lttng-tools babeltrace2
  libmodbus-dev
  libexpat1-dev
  libsystemd-dev  # sd_notify readiness and watchdog, and spdlog's journal sink (cellnet@.service)
  libvalijson-dev  # JSON Schema validation of the shipped net and cell files against share/cellnet/schema
  libgraphviz-dev  # issue 17: `cellnet export --to svg` lays the net out with Graphviz's library (gvc, cgraph)
  zsh  # the test of the zsh completion (tools/completion/_cellnet) loads it in zsh
  chromium  # the browser the live page's tests (cellnet web) drive headless
  cyclonedds-dev  # issue 15: the DDS gate transport between machines
  cyclonedds-tools  # issue 15: idlc, which compiles the gate messages' IDL
  iproute2  # `ip netns`: the multi-host DDS tests (issue 15) and the browser tests run in namespaces
  nftables  # issue 15: packet loss and cuts inside those hosts
)

# The live page's npm packages need node and npm; a machine may already have them from another source (NodeSource's
# nodejs carries its own npm and conflicts with Debian's npm package), so Debian's are asked for only when missing.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} > 0)); then
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages and not root; run as root or: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The live page's front-end libraries and its tests' browser driver, exactly as tools/web/package-lock.json pins
# them (npm ci); again only when the lock file changed since the last install.
web="$(cd "$(dirname "$0")" && pwd)/web"
if [[ ! "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ]]; then
  echo "setup: npm ci in tools/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
