// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file `cellnet run`: a whole cell, or a cell split by controller, until it stops.

#include <iosfwd>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/outcome.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime {

/// Runs a cell until it is stopped (or, with until_idle, until it is idle). Prints its log to `log` and
/// the reasons it refuses to start (file:line:col) to `err`.
/// Returns OK, REFUSED (configuration, net or plugin), USAGE (options.part names no controller) or FAULT
/// (unhandled alarm, lost device at exit, journal failure).
Outcome run_cell(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err);

/// Runs a cell split by controller (paper Fig. 10, 11): makes the cell's shared variables and gate board,
/// starts one `cellnet run ... --part CONTROLLER` supervisor per controller (`part_args` are the arguments
/// before
/// `--part`, options.device_program the program), and with until_idle stops them once every part is idle and
/// no gate message is in flight. `read_exit` reads each part's outcome from its exit status. Returns the
/// worse() of their outcomes, or REFUSED / FAULT when the split itself cannot start.
Outcome run_split_cell(const CellConfig& config, const RunOptions& options,
                       const std::vector<std::string>& part_args, const ExitStatusReader& read_exit,
                       std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime
