// SPDX-License-Identifier: Apache-2.0
#pragma once
// One controller's part of a split cell: its share of the net and devices, run by a supervisor of its own.

#include <ostream>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/outcome.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime::detail {

/// Runs the part `options.part` of the cell `config` split by controller: its devices, its part of the net,
/// the gates to the other controllers (started by the split launcher as `cellnet run ... --part CONTROLLER`).
/// Returns what run_cell does (REFUSED, USAGE for no such controller, FAULT).
Outcome run_part(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime::detail
