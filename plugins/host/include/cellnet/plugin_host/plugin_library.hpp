// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The host side of the plugin boundary: finding, opening and checking a device plugin library, and
/// reading the parameter table it declares.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/plugin/device_abi.h"
#include "cellnet/plugin/params.hpp"

namespace cellnet::plugin {

/// A plugin library opened with dlopen and checked; closed when destroyed.
class PluginLibrary {
 public:
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  /// The checked function table.
  [[nodiscard]] const cellnet_device_api& api() const { return *api_; }
  /// The file it was loaded from.
  [[nodiscard]] const std::string& path() const { return path_; }
  /// The parameters the plugin declares (read through describe_params, without creating a device); nullopt
  /// when it declares none or was built before the ABI had the table. The strings live as long as this library.
  [[nodiscard]] std::optional<std::vector<ParamSpec>> parameters() const;

 private:
  friend struct OpenResult open_plugin(const std::string& path);
  PluginLibrary(void* handle, const cellnet_device_api* api, std::string path)
      : handle_(handle), api_(api), path_(std::move(path)) {}
  void* handle_;
  const cellnet_device_api* api_;
  std::string path_;
};

/// A library, or the reason it was refused (naming the library).
struct OpenResult {
  std::unique_ptr<PluginLibrary> library;
  std::string error;
};

/// Opens a plugin file and checks its entry symbol, ABI version, table size and functions.
OpenResult open_plugin(const std::string& path);

/// The problems of a device's `params` against the table its plugin declares (none when it declares none).
std::vector<ParamProblem> check_device_params(const PluginLibrary& library, const Params& params);

/// A path, or why none could be given.
struct ResolveResult {
  std::string path;
  std::string error;
};

/// Finds a plugin named by path (relative to `base_dir`) or by name (`timer` finds `libcellnet_timer.so`,
/// `libtimer.so` or `timer.so` in the directories, in order). A path outside every directory is refused.
ResolveResult resolve_plugin(const std::string& spec, const std::string& base_dir, const std::vector<std::string>& dirs);

}  // namespace cellnet::plugin
