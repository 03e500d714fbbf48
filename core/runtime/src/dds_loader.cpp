// SPDX-License-Identifier: Apache-2.0
// Opening libcellnet_ipc_dds.so once per process, through the one loader of cellnet's own libraries.
#include "dds_loader.hpp"

#include <string>

#include "cellnet/plugin_host/own_library.hpp"

namespace cellnet::runtime::detail {
namespace {

/// The table, or why there is none: looked up once, the answer kept for the process.
struct LoadedDds {
  const ipc::DdsLibrary* table = nullptr;
  std::string error;
};

LoadedDds load_dds() {
  LoadedDds loaded;
  const auto entry = plugin::load_library_entry(ipc::dds_library_file, ipc::dds_library_entry,
                                                plugin::own_library_dirs(plugin::this_program()));
  if (entry.function == nullptr) {
    loaded.error = entry.error;
    return loaded;
  }
  using Entry = const ipc::DdsLibrary* (*)();
  const ipc::DdsLibrary* table = reinterpret_cast<Entry>(entry.function)();
  if (table == nullptr || table->version != ipc::dds_library_version || table->size < sizeof(ipc::DdsLibrary)) {
    loaded.error = std::string(ipc::dds_library_file) + " is from another build of cellnet (table version " +
                   (table == nullptr ? std::string("none") : std::to_string(table->version)) + ", this one " +
                   std::to_string(ipc::dds_library_version) + "): rebuild or reinstall cellnet";
    return loaded;
  }
  loaded.table = table;
  return loaded;
}

}  // namespace

ipc::Result<const ipc::DdsLibrary*> dds_library(std::string_view asked_by) {
  static const LoadedDds loaded = load_dds();  // thread-safe once: two parts of one process may ask at once
  if (loaded.table == nullptr) {
    return ipc::Error{ipc::ErrorCode::SYSTEM,
                      std::string(asked_by) + " needs Cyclone DDS, which cellnet cannot load: " + loaded.error};
  }
  return loaded.table;
}

}  // namespace cellnet::runtime::detail
