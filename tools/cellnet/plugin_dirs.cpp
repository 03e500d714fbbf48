// SPDX-License-Identifier: Apache-2.0
// The plugin search path of this process: its environment and the file it runs from.
#include "plugin_dirs.hpp"

#include <cstdlib>

#include "cellnet/plugin_host/own_library.hpp"
#include "cellnet/plugin_host/plugin_search_path.hpp"

namespace cellnet::cli {

std::vector<std::string> plugin_dirs(const std::vector<std::string>& config_dirs) {
  const char* env = std::getenv(plugin::PLUGIN_PATH_VARIABLE);
  return plugin::plugin_search_path(plugin::split_plugin_path(env != nullptr ? env : ""), config_dirs,
                                    plugin::this_program());
}

}  // namespace cellnet::cli
