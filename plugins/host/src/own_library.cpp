// SPDX-License-Identifier: Apache-2.0
// Finding and opening one of cellnet's own libraries in this program's own library directories.
#include "cellnet/plugin_host/own_library.hpp"

#include <dlfcn.h>

#include <filesystem>

#include "cellnet/plugin_host/plugin_search_path.hpp"

namespace cellnet::plugin {

std::string this_program() {
  std::error_code ec;
  const auto program = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : program.string();
}

std::vector<std::string> own_library_dirs(const std::string& program) { return default_plugin_dirs(program); }

LibraryEntry load_library_entry(const std::string& file_name, const std::string& entry_name,
                                const std::vector<std::string>& dirs) {
  LibraryEntry entry;
  std::string searched;
  for (const auto& dir : dirs) {
    const auto path = std::filesystem::path(dir) / file_name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      searched += (searched.empty() ? "" : ", ") + dir;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      entry.error = path.string() + ": cannot load it: " + (why != nullptr ? why : "unknown error");
      return entry;
    }
    entry.function = dlsym(handle, entry_name.c_str());
    if (entry.function == nullptr) {
      dlclose(handle);
      entry.error = path.string() + ": no entry symbol '" + entry_name + "': not this cellnet's library";
    }
    return entry;
  }
  entry.error = file_name + " is not installed: not found in " + (searched.empty() ? "no directory" : searched) +
                " (it is part of cellnet's build and package; rebuild or reinstall cellnet)";
  return entry;
}

}  // namespace cellnet::plugin
