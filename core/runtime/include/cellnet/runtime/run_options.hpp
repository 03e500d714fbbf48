// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file What `cellnet run` was asked, and the requests its signal handlers make: what every part of a
/// running cell may read (run.hpp, which starts the cell, sits above them all).

#include <atomic>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cellnet::runtime {

/// How much a cell logs: each level shows its own lines and those of every level after it.
enum class LogLevel { TRACE, DEBUG, INFO, WARN, ERROR };

/// The level a user named: trace, debug, info, warn or error; nullopt for anything else.
std::optional<LogLevel> parse_log_level(std::string_view name);

/// The level's name, as parse_log_level reads it.
const char* to_string(LogLevel level);

/// What `cellnet run` was asked.
struct RunOptions {
  bool until_idle = false;  ///< exit once the net is quiescent and no device is busy
  bool resume =
      false;  ///< go on from the cell's journal, taking over the stale segment and surviving devices
  bool resume_intact = false;  ///< with resume: from the last intact record of a damaged journal
  /// The `cellnet` executable: started as `cellnet device` for `mode: process`, and as `cellnet run ...
  /// --part` for each controller of a split cell.
  std::string device_program;
  /// Internal, not a user setting: false skips every trace ring write, so the benchmarks can measure what
  /// tracing costs (issue 7: at most 10%).
  bool trace_ring = true;
  /// Log each command as it is sent (`--log-commands`): time, seq, device, command, place.
  bool log_commands = false;
  /// The lowest level of the log lines shown (`--log-level`, else `CELLNET_LOG_LEVEL`); the summary always
  /// shows.
  LogLevel log_level = LogLevel::INFO;
  /// Internal: run only this controller's part of the cell split by controller; the split launcher starts one
  /// such supervisor per controller (`cellnet run --split-by controller`).
  std::string part;
  /// A split cell resumed with `--resume-or-fresh`: the controllers whose journals hold no records, started
  /// fresh while the others resume (the launcher refuses it where the others' journals show them run).
  std::vector<std::string> fresh_parts;
};

/// Asked from a signal handler: stop in order (SIGINT, SIGTERM) or stop every device at once (SIGUSR1).
struct StopRequests {
  std::atomic<bool> stop{false};
  std::atomic<bool> estop{false};
};

/// The process-wide requests that `cellnet run`'s signal handlers set.
/// @note Any thread, and signal handlers (lock-free atomics).
StopRequests& stop_requests();

}  // namespace cellnet::runtime
