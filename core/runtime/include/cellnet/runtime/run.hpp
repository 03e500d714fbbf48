#pragma once
/// @file `cellnet run`: a whole cell, or a cell split by controller, until it stops.

#include <iosfwd>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/run_options.hpp"

namespace cellnet::runtime {

/// Runs a cell until it is stopped (or, with until_idle, until it is idle). Prints its log to `log` and
/// the reasons it refuses to start (file:line:col) to `err`.
/// Returns the exit code of DESIGN.md: 0, 1 (refused configuration, net or plugin), 3 (unhandled alarm,
/// lost device at exit).
int run_cell(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err);

/// Runs a cell split by controller (paper Fig. 10, 11): makes the cell's shared variables and gate board, starts
/// one `cellnet run ... --part CONTROLLER` supervisor per controller (`part_args` are the arguments before
/// `--part`, options.device_program the program), and with until_idle stops them once every part is idle and no
/// gate message is in flight. Returns the worst of their exit codes (0, 1, 3), as run_cell does.
int run_split_cell(const CellConfig& config, const RunOptions& options, const std::vector<std::string>& part_args,
                   std::ostream& log, std::ostream& err);

}  // namespace cellnet::runtime
