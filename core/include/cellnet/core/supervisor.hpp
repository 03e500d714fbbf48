#pragma once
/// @file The supervisor behind `cellnet run`: one engine, the cell's device plugins, the segment, the control socket.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "cellnet/core/cell_config.hpp"

namespace cellnet::core {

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

/// What `cellnet device` was asked.
struct DeviceOptions {
  std::string cell;
  std::string name;
  std::string plugin;  ///< empty: the cell configuration's; a path must lie in the cell's plugin directories
};

/// Hosts one device of a running cell in this process until the cell stops it or goes away; it outlives a crashed
/// supervisor (stopping its motion once the supervisor is silent beyond the heartbeat limit) and re-attaches to
/// the one that resumes the cell. Returns 0 after
/// an orderly stop, 1 when the plugin is refused, 3 when it could not attach, 5 when no such cell runs.
int run_device(const DeviceOptions& options, std::ostream& err);

/// Asks a running `run_device` to stop (from a signal handler).
void request_device_stop() noexcept;

/// Asked from a signal handler: stop in order (SIGINT, SIGTERM) or stop every device at once (SIGUSR1).
struct StopRequests {
  std::atomic<bool> stop{false};
  std::atomic<bool> estop{false};
};

/// The process-wide requests that `cellnet run`'s signal handlers set.
StopRequests& stop_requests();

/// Bytes of a status's message one STATUS_TEXT trace event carries (in its values[1..4]).
inline constexpr std::size_t STATUS_TEXT_BYTES = 4 * sizeof(std::uint64_t);

/// Kinds of the events the supervisor writes to the cell's trace ring (ipc::TraceEvent::kind).
enum class TraceKind : std::uint32_t {
  FIRE = 1,     ///< subject: transition; values[0]: firing seq
  COMMAND = 2,  ///< subject: place; values[0]: command seq; values[1]: device index
  STATUS = 3,   ///< subject: place; values[0]: command seq; values[1]: 1 done, 2 failed
  SIGNAL = 4,   ///< subject: signal; values[0]: new value
  ALARM = 5,    ///< subject: alarm signal; values[0]: place
  DEVICE = 6,   ///< subject: device index; values[0]: 1 attached, 2 lost, 3 detached
  SAMPLE = 7,   ///< subject: sample id (`status --json` "samples" names it); values[0]: device index;
                ///< values[1]: value count; values[2..4]: the first three values (IEEE doubles as bits)
  FORCE = 8,    ///< subject: signal; values[0]: 1 forced, 0 released; values[1]: the value it has now
  RELOAD = 9,   ///< subject: new generation; values[0]: old content hash; values[1]: new content hash;
                ///< values[2]: places, values[3]: transitions of the new net (ids of later events refer to it)
  STATUS_TEXT = 10,  ///< part of the message of the STATUS event that follows: subject: its byte offset;
                     ///< values[0]: command seq; values[1..4]: up to STATUS_TEXT_BYTES bytes of text (0-padded)
  // 20 and up: breakpoints (kept apart from the kinds other parts append after 6).
  HOLD = 20,    ///< subject: transition; values[0]: 1 the engine holds before it, 0 it was continued
};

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

}  // namespace cellnet::core
