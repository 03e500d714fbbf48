// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's device processes and threads (iceoryx's ProcessManager): spawn, adopt, lose, respawn, stop.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "device/device_host.hpp"
#include "supervisor/cell_log.hpp"
#include "trace/cell_trace.hpp"

namespace cellnet::runtime::detail {

/// A device of the cell: hosted on a thread of ours, or in its own `cellnet device` process.
struct DeviceSlot {
  std::string name;
  ipc::EndpointId endpoint = 0;
  DeviceMode mode = DeviceMode::IN_PROCESS;
  std::string plugin;  ///< resolved path
  std::map<std::string, std::string> params;
  std::unique_ptr<DeviceHost> host;  ///< in-process only
  pid_t pid = -1;                    ///< process only, -1 when not running
  bool adopted = false;  ///< a process that outlived the supervisor before us: not our child
  std::chrono::steady_clock::time_point respawn_at{};
  ipc::EndpointCounters counted;  ///< its counters as last logged
};

/// Starts the cell's devices, watches them (attach, loss, a hung heartbeat), restarts a lost process and stops
/// them all in order at the end.
/// @note The engine thread only.
class DeviceFleet {
 public:
  /// The devices `slots` (slot i on endpoint i) of `segment`; processes run `program` (`cellnet`) as
  /// `cellnet device --cell CELL --name NAME --plugin PATH`. `resumed`: processes of a dead supervisor may survive.
  /// `where` names the configuration in what err is told.
  DeviceFleet(ipc::CellSegment& segment, std::vector<DeviceSlot> slots, std::string program, std::string cell,
              std::chrono::milliseconds heartbeat_limit, bool resumed, const CellLog& log, std::ostream& err,
              CellTrace& trace, std::string where);
  ~DeviceFleet();
  DeviceFleet(const DeviceFleet&) = delete;
  DeviceFleet& operator=(const DeviceFleet&) = delete;

  /// Starts every device and waits (10 s at most) until each attached and beat once; `attached` hears of each.
  /// `beat` runs while it waits. False (with the reason written to err) when one fails or does not attach.
  /// @note Blocks up to 10 s.
  bool start(const std::function<void(ipc::EndpointId)>& attached, const std::function<void()>& beat);
  /// Checks the peers once: a lost device's process is killed and restarted a moment later. Returns what changed
  /// (the caller tells the router).
  std::vector<ipc::PeerEvent> poll();
  /// Restarts the processes lost a moment ago.
  void respawn_lost();
  /// What went wrong without stopping anything (status --json's counters) is logged as a warning when it grows.
  void warn_of_new_counts();
  /// Stops every device: threads asked to end and joined, processes sent SIGTERM and killed after a grace period.
  /// @note Blocks up to 2 s per process.
  void stop();

  /// True when the device may be sent to.
  [[nodiscard]] bool attached(ipc::EndpointId endpoint) const { return monitor_.attached(endpoint); }
  [[nodiscard]] const std::vector<DeviceSlot>& slots() const { return slots_; }
  /// Devices lost so far.
  [[nodiscard]] std::uint64_t lost() const { return lost_; }

 private:
  bool spawn(DeviceSlot& slot);
  bool failed_before_attaching(DeviceSlot& slot);
  void adopt_surviving_processes();
  [[nodiscard]] bool adopted_gone(const DeviceSlot& slot) const;

  ipc::CellSegment& segment_;
  std::vector<DeviceSlot> slots_;
  std::string program_;
  std::string cell_;
  bool resumed_;
  const CellLog& log_;
  std::ostream& err_;
  CellTrace& trace_;
  std::string where_;
  ipc::PeerMonitor monitor_;
  std::uint64_t lost_ = 0;
};

}  // namespace cellnet::runtime::detail
