// SPDX-License-Identifier: Apache-2.0
#pragma once
// One controller's part of a split cell: its share of the net and devices, run by a supervisor of its own.

#include <ostream>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/outcome.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime::detail {

/// The environment variable the split launcher sets to its process id for the parts it starts: a part whose
/// parent it names has a launcher, any other was started on its own (`--part C`, maybe on another machine).
inline constexpr const char* SPLIT_LAUNCHER_ENV = "CELLNET_SPLIT_LAUNCHER";

/// Runs the part `options.part` of the cell `config` split by controller: its devices, its part of the net,
/// the gates to the other controllers (started by the split launcher as `cellnet run ... --part CONTROLLER`).
/// Returns what run_cell does (REFUSED, USAGE for no such controller, FAULT).
Outcome run_part(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime::detail
