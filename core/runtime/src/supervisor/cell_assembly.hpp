// SPDX-License-Identifier: Apache-2.0
#pragma once
// Assembling a cell before it runs: its net checked, its segment made, its plugins loaded, its services
// started.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/cell_statistics.hpp"
#include "cellnet/runtime/hot_reload.hpp"
#include "cellnet/runtime/run_options.hpp"
#include "supervisor/cell_log.hpp"
#include "supervisor/cell_variables.hpp"
#include "supervisor/command_router.hpp"
#include "supervisor/device_fleet.hpp"
#include "supervisor/gate_seam.hpp"
#include "supervisor/journal_keeper.hpp"
#include "supervisor/ros_bridge.hpp"
#include "trace/cell_trace.hpp"

namespace cellnet::runtime::detail {

/// Everything a running cell is made of: assembled by assemble_cell, driven by the Supervisor.
/// @note The engine thread owns it; the control server's thread reaches it only through posted tasks (and the
/// parts that never change after assembly: config, devices' names and parameters, the clock).
struct Cell {
  /// A cell of `config` (a part's configuration when `part` is set) run as `options` asks.
  Cell(const CellConfig& cell_config, const RunOptions& run_options, std::ostream& log_stream,
       std::ostream& err_stream, const PartRole* part_role)
      : config(cell_config),
        options(run_options),
        err(err_stream),
        clock(cell_config.time_scale),
        log(log_stream, clock, run_options.log_level, part_role ? part_role->controller : std::string{}),
        part(part_role),
        journal(cell_config, log, err_stream) {}

  const CellConfig& config;
  RunOptions options;
  std::ostream& err;
  CellClock clock;  ///< before log, which stamps with it
  CellLog log;
  const PartRole* part;  ///< set when this supervisor runs one controller's part of a split cell
  /// A part's whole split net (part->whole, then what a reload of the split cell brought): alarms are judged by it.
  std::shared_ptr<const net::CompiledNet> whole;
  /// A split cell's reload holds this part between its phases (split_reload): nothing fires.
  bool reload_held = false;
  std::shared_ptr<const net::CompiledNet> net;
  NetIdentity identity;
  std::unique_ptr<ipc::CellSegment> segment;  ///< destroyed after everything that uses it
  std::unique_ptr<CellTrace> trace;
  std::unique_ptr<CellVariables> variables;
  std::unique_ptr<engine::Engine> engine;
  std::unique_ptr<DeviceFleet> fleet;
  std::unique_ptr<CommandRouter> router;
  JournalKeeper journal;
  CellStatistics statistics;  ///< cycle times and utilisation, fed by the write phase (rebuilt on a resume)
  std::unique_ptr<GateSeam> gates;  ///< a part's gate messages to and from the other controllers
  std::unique_ptr<ipc::ControlServer> server;
  std::unique_ptr<RosBridge> ros;  ///< `ros: {topics: true}`: the topics a ROS 2 node reads
  std::vector<std::string> unhandled_alarms;  ///< raised alarms that stop the cell (judge_alarm): it holds
  /// A part of a split cell: the unhandled alarms of other controllers it holds for until they are acknowledged.
  std::vector<std::string> remote_alarms;
  /// The message of each alarm at its last raise, by name: what a device said with a failed:PLACE, "" for the
  /// others. Shown while the alarm is raised.
  std::map<std::string, std::string, std::less<>> alarm_messages;
  std::uint64_t alarms = 0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  /// The devices of the whole cell (every part's, for a part of a split cell).
  [[nodiscard]] const std::vector<DeviceConfig>& cell_devices() const {
    return part ? part->cell_devices : config.devices;
  }
  /// The message of a raised alarm ("" when it has none).
  [[nodiscard]] std::string alarm_message(std::string_view alarm) const {
    const auto it = alarm_messages.find(alarm);
    return it == alarm_messages.end() ? std::string() : it->second;
  }
  /// Their names.
  [[nodiscard]] std::vector<std::string> device_names() const;
  /// Tells the devices the supervisor is alive (they stop their motion when it falls silent).
  void beat() const {
    segment->layout().header.supervisor_beat_ns.store(ipc::monotonic_ns(), std::memory_order_relaxed);
  }
};

/// Loads and checks the net, makes the segment, loads the plugins, builds the engine (restored from the
/// journal on a resume), opens the journal and the control socket. False (reasons written to cell.err) when
/// the cell cannot start; nothing runs yet.
bool assemble_cell(Cell& cell);

/// FILE:LINE:COL lines for each action of `net` that names a device the cell does not have.
std::vector<std::string> unknown_devices(const net::CompiledNet& net, const std::string& cell,
                                         const std::vector<std::string>& devices);

}  // namespace cellnet::runtime::detail
