#!/usr/bin/env bash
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
  cyclonedds-dev  # issue 15: the DDS gate transport between machines
  cyclonedds-tools  # issue 15: idlc, which compiles the gate messages' IDL
  iproute2  # issue 15: `ip netns` hosts of the multi-host tests
  nftables  # issue 15: packet loss and cuts inside those hosts
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "setup: missing packages and not root; run as root or: apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
