// SPDX-License-Identifier: Apache-2.0
// Finding and opening the tracepoint provider beside the plugins; without LTTng in the build, nothing to load.
#include "trace/lttng_provider.hpp"

#ifdef CELLNET_WITH_LTTNG
#include <dlfcn.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "cellnet/plugin_host/plugin_search_path.hpp"
#endif

namespace cellnet::runtime::detail {

#ifdef CELLNET_WITH_LTTNG
namespace {

bool open_provider() noexcept {
  try {
    std::error_code ec;
    const auto program = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return false;
    for (const auto& dir : plugin::default_plugin_dirs(program.string())) {
      const auto path = std::filesystem::path(dir) / "libcellnet_lttng_provider.so";
      if (!std::filesystem::is_regular_file(path, ec)) continue;
      // Never closed: a session may refer to the probes until the process ends.
      return dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL) != nullptr;
    }
  } catch (...) {
    // Out of memory while building a path: tracing stays off, the cell runs.
  }
  return false;
}

}  // namespace

bool load_lttng_provider() noexcept {
  static const bool loaded = open_provider();
  return loaded;
}
#else
bool load_lttng_provider() noexcept { return false; }
#endif

}  // namespace cellnet::runtime::detail
