// SPDX-License-Identifier: Apache-2.0
// dlopen, the entry symbol and the ABI checks; path resolution against the configured plugin directories.
#include "cellnet/plugin_host/plugin_library.hpp"

#include <dlfcn.h>

#include <filesystem>

namespace cellnet::plugin {
namespace {

/// The table must hold at least the members of ABI version 1's first release.
constexpr std::uint32_t MIN_TABLE_SIZE = offsetof(cellnet_device_api, last_command) + sizeof(void*);
/// A table at least this large has describe_params (appended later; an older plugin's table ends before it).
constexpr std::uint32_t DESCRIBING_TABLE_SIZE = offsetof(cellnet_device_api, describe_params) + sizeof(void*);

bool inside(const std::filesystem::path& file, const std::filesystem::path& dir) {
  auto rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

OpenResult open_plugin(const std::string& path) {
  OpenResult result;
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    result.error = path + ": cannot load the plugin: " + (why ? why : "unknown error");
    return result;
  }
  auto fail = [&](const std::string& why) {
    dlclose(handle);
    result.error = path + ": " + why;
    return std::move(result);
  };
  void* symbol = dlsym(handle, CELLNET_DEVICE_ENTRY_NAME);
  if (symbol == nullptr) {
    return fail("no entry symbol '" CELLNET_DEVICE_ENTRY_NAME
                "': not a cellnet device plugin (register the device with CELLNET_REGISTER_DEVICE)");
  }
  auto entry = reinterpret_cast<cellnet_device_entry_fn>(symbol);
  const cellnet_device_api* api = entry();
  if (api == nullptr) return fail("the entry function returned no table");
  if (api->abi_version != CELLNET_DEVICE_ABI_VERSION) {
    return fail("built for device ABI version " + std::to_string(api->abi_version) + ", this cellnet expects version " +
                std::to_string(CELLNET_DEVICE_ABI_VERSION) + "; rebuild the plugin against this cellnet");
  }
  if (api->size < MIN_TABLE_SIZE) {
    return fail("its function table is " + std::to_string(api->size) + " bytes, smaller than version " +
                std::to_string(CELLNET_DEVICE_ABI_VERSION) + "'s " + std::to_string(MIN_TABLE_SIZE));
  }
  if (api->kind == nullptr || api->create == nullptr || api->destroy == nullptr || api->configure == nullptr ||
      api->activate == nullptr || api->deactivate == nullptr || api->take_command == nullptr ||
      api->step == nullptr || api->stop == nullptr || api->last_command == nullptr) {
    return fail("its function table has a missing (null) entry");
  }
  result.library.reset(new PluginLibrary(handle, api, path));
  return result;
}

std::optional<std::vector<ParamSpec>> PluginLibrary::parameters() const {
  if (api_->size < DESCRIBING_TABLE_SIZE || api_->describe_params == nullptr) return std::nullopt;
  const cellnet_param_table* table = api_->describe_params();
  // A spec smaller than ours is of a layout this host cannot read: the parameters go unchecked, as before.
  if (table == nullptr || table->size < sizeof(cellnet_param_spec) || (table->specs == nullptr && table->count > 0)) {
    return std::nullopt;
  }
  std::vector<ParamSpec> out;
  // Stepped by the plugin's own spec size: a newer plugin's specs may have grown at their end.
  const auto* bytes = reinterpret_cast<const unsigned char*>(table->specs);
  for (std::uint32_t i = 0; i < table->count; ++i) {
    out.push_back(from_c_spec(*reinterpret_cast<const cellnet_param_spec*>(bytes + std::size_t{i} * table->size)));
  }
  return out;
}

std::vector<ParamProblem> check_device_params(const PluginLibrary& library, const Params& params) {
  const auto table = library.parameters();
  if (!table) return {};
  return check_params(*table, params).problems;
}

ResolveResult resolve_plugin(const std::string& spec, const std::string& base_dir, const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  ResolveResult result;
  std::error_code ec;
  std::vector<fs::path> roots;
  for (const auto& d : dirs) {
    fs::path p = fs::path(d).is_absolute() ? fs::path(d) : fs::path(base_dir) / d;
    roots.push_back(fs::weakly_canonical(p, ec));
  }
  std::string listed;
  for (const auto& r : roots) listed += (listed.empty() ? "" : ", ") + r.string();
  const bool is_path = spec.find('/') != std::string::npos || fs::path(spec).extension() == ".so";
  if (is_path) {
    fs::path p = fs::path(spec).is_absolute() ? fs::path(spec) : fs::path(base_dir) / spec;
    fs::path file = fs::weakly_canonical(p, ec);
    for (const auto& r : roots) {
      if (inside(file, r)) {
        if (!fs::exists(file)) {
          result.error = "plugin " + file.string() + " does not exist";
          return result;
        }
        result.path = file.string();
        return result;
      }
    }
    result.error = "plugin " + file.string() + " is outside the configured plugin directories (" +
                   (listed.empty() ? std::string("none configured") : listed) + ")";
    return result;
  }
  for (const auto& r : roots) {
    for (const std::string& name : {"libcellnet_" + spec + ".so", "lib" + spec + ".so", spec + ".so"}) {
      if (fs::exists(r / name)) {
        result.path = (r / name).string();
        return result;
      }
    }
  }
  result.error = "no plugin named '" + spec + "' in the plugin directories (" +
                 (listed.empty() ? std::string("none configured") : listed) + ")";
  return result;
}

}  // namespace cellnet::plugin
