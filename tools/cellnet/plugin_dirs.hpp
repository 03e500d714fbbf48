// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The plugin directories a command of this program searches.

#include <string>
#include <vector>

namespace cellnet::cli {

/// CELLNET_PLUGIN_PATH's directories, then `config_dirs` (a cell file's `plugin_dirs`), then this program's
/// own build or install tree's plugin directories.
std::vector<std::string> plugin_dirs(const std::vector<std::string>& config_dirs);

}  // namespace cellnet::cli
