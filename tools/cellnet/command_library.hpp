// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The body of a command that needs a heavy library (OpenCV for `vision`), loaded only when that command
/// runs, from this program's own build or install tree.

#include <string>
#include <vector>

namespace cellnet::cli {

/// An entry function of a command library, or why there is none.
struct CommandEntry {
  void* function = nullptr;  ///< the entry symbol's address; null when `error` says why
  std::string error;
};

/// The directories searched for a command library: those of the program at `program` (default_plugin_dirs), never
/// CELLNET_PLUGIN_PATH or a cell's `plugin_dirs`, which hold device plugins, not cellnet's own code.
std::vector<std::string> command_library_dirs(const std::string& program);

/// Loads `file_name` from the first of `dirs` that holds it and looks up `entry_name` in it. The library stays
/// loaded until the process ends (the command runs once; unloading OpenCV's threads is not worth the risk).
/// The error names the library, the directories searched, or what dlopen or dlsym said.
CommandEntry load_command_entry(const std::string& file_name, const std::string& entry_name,
                                const std::vector<std::string>& dirs);

}  // namespace cellnet::cli
