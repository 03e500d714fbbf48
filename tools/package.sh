#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Makes the Debian package of a build tree: tools/package.sh [--no-build] [TREE [OUT_DIR]]
#   TREE defaults to build (the dev tree), OUT_DIR to TREE/package; prints the path of the .deb made.
# The tree is built first (and its libdir set to Debian's multiarch one) unless --no-build says it already is.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=1
if [[ ${1:-} == --no-build ]]; then build=0; shift; fi
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '3,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
tree=$(realpath -m "${1:-$root/build}")
out=$(realpath -m "${2:-$tree/package}")
if [[ ! -f $tree/CPackConfig.cmake ]]; then
  echo "package.sh: $tree is not a configured cellnet build tree (tools/build.sh dev makes build/)" >&2
  exit 2
fi
if ((build)); then
  multiarch=$(gcc -print-multiarch)
  libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$tree/CMakeCache.txt")
  # A tree configured before the libdir default was multiarch keeps `lib`; the package wants Debian's.
  [[ $libdir == "lib/$multiarch" ]] || cmake -B "$tree" -DCMAKE_INSTALL_LIBDIR="lib/$multiarch" >/dev/null
  cmake --build "$tree" -j "$(nproc)" >/dev/null
fi
mkdir -p "$out"
cpack --config "$tree/CPackConfig.cmake" -G DEB -B "$out" >"$out/cpack.log" 2>&1 || { cat "$out/cpack.log" >&2; exit 1; }
rm -rf "$out/_CPack_Packages"
deb=$(ls -t "$out"/cellnet_*.deb | head -n 1)
echo "$deb"
