#pragma once
// `cellnet run CELL.yaml --split-by controller`: the process that makes what a split cell's controllers share,
// starts one supervisor process per controller and sees them idle.

#include <ostream>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime::detail {

/// Runs the split cell `config` until its controllers end (or, with until_idle, are all idle with no gate message
/// in flight); `part_args` start each controller (before `--part CONTROLLER`). Returns the worst exit code.
/// @note Blocks; the calling thread polls the controllers.
int launch_split_cell(const CellConfig& config, const RunOptions& options, const std::vector<std::string>& part_args,
                      std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime::detail
