#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# What plugins/README.md tells a new user to do: install cellnet into a prefix, build the template plugin out of
# tree with find_package(cellnet), wire it into a cell, and run the cell to completion.
# Usage: out_of_tree_plugin.sh BUILD_DIR SOURCE_DIR WORK_DIR [PREFIX]
#   PREFIX: an installed cellnet (e.g. the unpacked .deb's usr/) to use instead of installing BUILD_DIR.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$3
prefix=${4:-$work/prefix}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
[[ $# -ge 4 ]] || cmake --install "$build_dir" --prefix "$prefix" >install.log
cmake -S "$source_dir/plugins/template" -B plugin-build -DCMAKE_PREFIX_PATH="$prefix" >configure.log
cmake --build plugin-build >build.log
test -f plugin-build/libcellnet_template.so

cat >net.yaml <<'NET'
net: worker_demo
places:
  - {id: idle, tokens: 1}
  - id: working
    action: {device: worker, command: run, params: {duration: 0.2}, timeout: 5}
  - checked
  - done
transitions:
  - {id: begin, in: [idle], out: [working], permissive: [start]}
  - {id: finished, in: [working], out: [checked]}
  - {id: settle, in: [checked], out: [done], inhibitive: [worker.busy]}
NET
cat >cell.yaml <<CELL
cell: oot-$$
net: net.yaml
plugin_dirs: [plugin-build]
devices:
  - {name: worker, plugin: template, params: {default_duration: 0.5}}
autostart: true
CELL
"$prefix/bin/cellnet" run cell.yaml --until-idle >run.log 2>&1 || { cat run.log; exit 1; }
grep -q "summary: final marking: done" run.log || { cat run.log; exit 1; }
grep -q "commands: worker 1" run.log || { cat run.log; exit 1; }
echo "out-of-tree plugin: installed, built, and ran a cell to completion"
