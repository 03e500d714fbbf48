// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file cellnet's own libraries that only some commands need (OpenCV for `vision`, Graphviz for `export --to
/// svg`, Cyclone DDS for split cells over DDS and the ROS 2 topics), loaded the first time they are needed, from
/// this program's own build or install tree, so that no other command maps them.

#include <string>
#include <vector>

namespace cellnet::plugin {

/// An entry function of one of cellnet's own libraries, or why there is none.
struct LibraryEntry {
  void* function = nullptr;  ///< the entry symbol's address; null when `error` says why
  std::string error;
};

/// The file this process runs from (/proc/self/exe), or empty when it cannot be read.
std::string this_program();

/// The directories searched for one of cellnet's own libraries: those of the program at `program`
/// (default_plugin_dirs), never CELLNET_PLUGIN_PATH or a cell's `plugin_dirs`, which hold device plugins, not
/// cellnet's own code.
std::vector<std::string> own_library_dirs(const std::string& program);

/// Loads `file_name` from the first of `dirs` that holds it and looks up `entry_name` in it. The library stays
/// loaded until the process ends (unloading a library whose threads may still run is not worth the risk).
/// The error names the library, the directories searched, or what dlopen or dlsym said.
/// @note Any thread (dlopen serialises); blocks while the library and its dependencies are mapped.
LibraryEntry load_library_entry(const std::string& file_name, const std::string& entry_name,
                                const std::vector<std::string>& dirs);

}  // namespace cellnet::plugin
