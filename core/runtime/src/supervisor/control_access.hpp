// SPDX-License-Identifier: Apache-2.0
#pragma once
// Who may use a cell's control socket, from its configuration: the segment's mode, or 0660 and the
// `control_group:` when one is named.

#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/runtime/cell_config.hpp"

namespace cellnet::runtime::detail {

/// The control socket's mode and group for a cell (segment.mode was validated as octal when the file was read).
ipc::ControlAccess control_access(const CellConfig& config);

}  // namespace cellnet::runtime::detail
