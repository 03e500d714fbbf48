// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Where plugins are looked for: CELLNET_PLUGIN_PATH, then a cell file's `plugin_dirs`, then the
/// directories of this build or installation, found relative to the program so an install tree can move.

#include <string>
#include <string_view>
#include <vector>

namespace cellnet::plugin {

/// The environment variable whose colon-separated directories are searched before all others.
inline constexpr const char* PLUGIN_PATH_VARIABLE = "CELLNET_PLUGIN_PATH";

/// The directories of a colon-separated list, in order; empty entries are skipped.
std::vector<std::string> split_plugin_path(std::string_view colon_list);

/// The plugin directories of the program at `program` (its file, e.g. /usr/bin/cellnet): the install tree's
/// GNUInstallDirs plugin directory (`../lib/<multiarch>/cellnet` beside `bin/`) and a build tree's `../lib`.
std::vector<std::string> default_plugin_dirs(const std::string& program);

/// The whole search path, in order: `env_dirs` (CELLNET_PLUGIN_PATH), `config_dirs` (a cell file's
/// `plugin_dirs`, which add to the defaults instead of replacing them), then `default_plugin_dirs(program)`;
/// a directory named twice is kept at its first place.
std::vector<std::string> plugin_search_path(const std::vector<std::string>& env_dirs,
                                            const std::vector<std::string>& config_dirs, const std::string& program);

}  // namespace cellnet::plugin
