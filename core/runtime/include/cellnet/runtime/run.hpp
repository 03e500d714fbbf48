#pragma once
/// @file `cellnet run`: a whole cell, or a cell split by controller, until it stops.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"

namespace cellnet::runtime {

/// What `cellnet run` was asked.
struct RunOptions {
  bool until_idle = false;  ///< exit once the net is quiescent and no device is busy
  bool resume = false;      ///< go on from the cell's journal, taking over the stale segment and surviving devices
  bool resume_intact = false;  ///< with resume: from the last intact record of a damaged journal
  std::string device_program;  ///< the `cellnet` executable, started as `cellnet device` for `mode: process`
  /// Internal, not a user setting: false skips every trace ring write, so the benchmarks can measure what
  /// tracing costs (issue 7: at most 10%).
  bool trace_ring = true;
  /// Log each command as it is sent (`--log-commands`): time, seq, device, command, place.
  bool log_commands = false;
  /// Internal: run only this controller's part of the cell split by controller; the split launcher starts one
  /// such supervisor per controller (`cellnet run --split-by controller`).
  std::string part;
};

/// Asked from a signal handler: stop in order (SIGINT, SIGTERM) or stop every device at once (SIGUSR1).
struct StopRequests {
  std::atomic<bool> stop{false};
  std::atomic<bool> estop{false};
};

/// The process-wide requests that `cellnet run`'s signal handlers set.
StopRequests& stop_requests();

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
