#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian package as a user gets it: made by tools/package.sh from this (built) tree, its dependencies
# declared, unpacked into a scratch root (dpkg-deb -x), the carrying cell run there with the unpacked binary
# and plugins only, `vision detect` run there (its detector is a library of its own, libcellnet_vision_command.so),
# a cell with ROS 2 topics run there (Cyclone DDS comes from libcellnet_ipc_dds.so), and the plugin template built
# against the unpacked CMake package.
# Usage: deb_package.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "deb_package: $*" >&2; exit 1; }

deb=$("$source_dir/tools/package.sh" --no-build "$build_dir" "$work/out")
[[ -f $deb ]] || fail "tools/package.sh made no .deb"
depends=$(dpkg-deb -f "$deb" Depends)
for needed in libc6 libstdc++6 libyaml-cpp libddsc; do
  [[ $depends == *"$needed"* ]] || fail "Depends lacks $needed: $depends"
done
[[ $(dpkg-deb -f "$deb" Recommends) == *libyaml-cpp-dev* ]] || fail "Recommends lacks the CMake package's needs"

root=$work/root
dpkg-deb -x "$deb" "$root"
usr=$root/usr
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build_dir/CMakeCache.txt")
for file in bin/cellnet "$libdir/cellnet/libcellnet_timer.so" "$libdir/cellnet/libcellnet_arm.so" \
            "$libdir/cellnet/libcellnet_vision_command.so" "$libdir/cellnet/libcellnet_ipc_dds.so" \
            "$libdir/cmake/cellnet/cellnetConfig.cmake" include/cellnet/plugin/device_abi.h \
            share/cellnet/nets/carrying.yaml share/cellnet/configs/carrying-sim.yaml share/man/man1/cellnet.1 \
            share/man/man1/cellnet-run.1 share/bash-completion/completions/cellnet; do
  [[ -e $usr/$file ]] || fail "the package lacks usr/$file"
done
if [[ -e $build_dir/lib/libcellnet_svg_render.so && ! -e $usr/$libdir/cellnet/libcellnet_svg_render.so ]]; then
  fail "the package lacks export --to svg's Graphviz library"
fi

# The unpacked tree is on its own: no build directory, no plugin path from the environment.
cell=deb-$$
(cd "$work" && env -u CELLNET_PLUGIN_PATH "$usr/bin/cellnet" run "$usr/share/cellnet/configs/carrying-sim.yaml" \
   --until-idle --set cell=$cell >run.log 2>&1) || { cat "$work/run.log"; fail "the carrying cell failed"; }
rm -f /dev/shm/cellnet-run."$cell".*  # the simulated world the cell leaves for inspection
grep -q "final marking" "$work/run.log" || { cat "$work/run.log"; fail "no summary"; }
"$usr/bin/cellnet" --version | grep -q "^cellnet " || fail "--version of the unpacked binary"
# One bright 30 x 12 px part on a dark table, as an ASCII PGM.
awk 'BEGIN { print "P2\n64 48\n255"; for (y = 0; y < 48; y++) { row = "";
       for (x = 0; x < 64; x++) row = row ((x >= 17 && x < 47 && y >= 18 && y < 30) ? " 220" : " 20"); print row } }' \
  >"$work/part.pgm"
(cd "$work" && env -u CELLNET_PLUGIN_PATH "$usr/bin/cellnet" vision detect part.pgm >vision.log 2>&1) ||
  { cat "$work/vision.log"; fail "vision detect with the unpacked detector library"; }
grep -q "^part.pgm: 1 part" "$work/vision.log" || { cat "$work/vision.log"; fail "vision detect found no part"; }

# One firing and no device, its marking on ROS 2 topics: the unpacked binary opens the unpacked DDS library.
printf 'net: once\nplaces:\n  - {id: idle, tokens: 1}\n  - done\ntransitions:\n  - {id: go, in: [idle], out: [done]}\n' \
  >"$work/once.yaml"
printf 'cell: deb-ros-%s\nnet: once.yaml\nros: {topics: true, domain: %s}\n' $$ $((1 + $$ % 200)) >"$work/ros.yaml"
(cd "$work" && env -u CELLNET_PLUGIN_PATH "$usr/bin/cellnet" run ros.yaml --until-idle >ros.log 2>&1) ||
  { cat "$work/ros.log"; fail "a cell with ROS 2 topics with the unpacked DDS library"; }
grep -q "ROS 2 topics under rt/cellnet/" "$work/ros.log" || { cat "$work/ros.log"; fail "no ROS 2 topics"; }

"$source_dir/tests/plugins/host/out_of_tree_plugin.sh" "$build_dir" "$source_dir" "$work/plugin" "$usr"
echo "deb package: $(basename "$deb") unpacked, ran the carrying cell, vision detect and a ROS 2 cell, built the template plugin against it"
