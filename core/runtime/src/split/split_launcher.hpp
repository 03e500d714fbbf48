// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet run CELL.yaml --split-by controller`: the process that makes what a split cell's controllers
// share, starts one supervisor process per controller and sees them idle.

#include <ostream>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/outcome.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime::detail {

/// Runs the split cell `config` until its controllers end (or, with until_idle, are all idle with no gate
/// message in flight); `part_args` start each controller (before `--part CONTROLLER`), `read_exit` reads the
/// outcome of each from its exit status. Returns the worse() of their outcomes.
/// @note Blocks; the calling thread polls the controllers.
Outcome launch_split_cell(const CellConfig& config, const RunOptions& options,
                          const std::vector<std::string>& part_args, const ExitStatusReader& read_exit,
                          std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime::detail
