// SPDX-License-Identifier: Apache-2.0
#pragma once
// The plugins' run objects of a cell (cellnet/plugin/run_objects.hpp): removed when the cell starts fresh.

#include <string>

namespace cellnet::runtime::detail {

/// Removes every shared-memory object named run_object_name(cell, ...), whichever plugin made it; returns how
/// many went. A resumed cell keeps them (its simulated parts stay where they were).
int remove_run_objects(const std::string& cell);

}  // namespace cellnet::runtime::detail
