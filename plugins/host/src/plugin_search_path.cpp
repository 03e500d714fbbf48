// SPDX-License-Identifier: Apache-2.0
// The plugin search path: the environment's directories, the cell file's, and the program's own.
#include "cellnet/plugin_host/plugin_search_path.hpp"

#include <algorithm>
#include <filesystem>

namespace cellnet::plugin {

std::vector<std::string> split_plugin_path(std::string_view colon_list) {
  std::vector<std::string> dirs;
  std::size_t start = 0;
  while (start <= colon_list.size()) {
    const std::size_t end = std::min(colon_list.find(':', start), colon_list.size());
    if (end > start) dirs.emplace_back(colon_list.substr(start, end - start));
    start = end + 1;
  }
  return dirs;
}

std::vector<std::string> default_plugin_dirs(const std::string& program) {
  if (program.empty()) return {};
  const auto bin = std::filesystem::path(program).parent_path();
  // CELLNET_PLUGIN_DIR_FROM_BINDIR is GNUInstallDirs' plugin directory relative to its bindir (CMakeLists.txt).
  return {(bin / CELLNET_PLUGIN_DIR_FROM_BINDIR).lexically_normal().string(),
          (bin / ".." / "lib").lexically_normal().string()};
}

std::vector<std::string> plugin_search_path(const std::vector<std::string>& env_dirs,
                                            const std::vector<std::string>& config_dirs, const std::string& program) {
  std::vector<std::string> dirs;
  auto add = [&dirs](const std::vector<std::string>& more) {
    for (const auto& d : more)
      if (std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
  };
  add(env_dirs);
  add(config_dirs);
  add(default_plugin_dirs(program));
  return dirs;
}

}  // namespace cellnet::plugin
