// SPDX-License-Identifier: Apache-2.0
// The plugin search path of this process: its environment and the file it runs from.
#include "plugin_dirs.hpp"

#include <cstdlib>
#include <filesystem>

#include "cellnet/plugin_host/plugin_search_path.hpp"

namespace cellnet::cli {

std::string this_program() {
  std::error_code ec;
  const auto program = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : program.string();
}

std::vector<std::string> plugin_dirs(const std::vector<std::string>& config_dirs) {
  const char* env = std::getenv(plugin::PLUGIN_PATH_VARIABLE);
  return plugin::plugin_search_path(plugin::split_plugin_path(env != nullptr ? env : ""), config_dirs,
                                    this_program());
}

}  // namespace cellnet::cli
