// SPDX-License-Identifier: Apache-2.0
// Removing a cell's run objects: whatever /dev/shm holds under the cell's run prefix.
#include "device/run_objects.hpp"

#include <sys/mman.h>

#include <filesystem>
#include <system_error>

#include "cellnet/plugin/run_objects.hpp"

namespace cellnet::runtime::detail {

int remove_run_objects(const std::string& cell) {
  const std::string prefix = plugin::run_object_prefix(cell);
  int removed = 0;
  std::error_code ec;
  // POSIX shared memory is /dev/shm on Linux; shm_unlink by name, as the objects were made.
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(prefix) && ::shm_unlink(("/" + name).c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace cellnet::runtime::detail
