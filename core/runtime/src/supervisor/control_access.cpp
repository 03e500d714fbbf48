// SPDX-License-Identifier: Apache-2.0
#include "supervisor/control_access.hpp"

#include <string>

namespace cellnet::runtime::detail {

ipc::ControlAccess control_access(const CellConfig& config) {
  if (!config.control_group.empty()) return {0660, config.control_gid};
  return {static_cast<unsigned>(std::stoul(config.segment_mode, nullptr, 8))};
}

}  // namespace cellnet::runtime::detail
