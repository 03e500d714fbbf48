// SPDX-License-Identifier: Apache-2.0
#pragma once
// The supervisor of one cell (or of one controller's part of a split cell): its loop, read -> update ->
// write.

#include <chrono>
#include <cstdint>
#include <ostream>
#include <span>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/outcome.hpp"
#include "cellnet/runtime/run_options.hpp"
#include "device/held_clock.hpp"
#include "supervisor/cell_assembly.hpp"
#include "supervisor/control_verbs.hpp"
#include "supervisor/gate_seam.hpp"
#include "supervisor/service_notifier.hpp"

namespace cellnet::runtime::detail {

/// Runs a cell: assembles it, starts its devices, then loops until it stops: read (the devices' rings, the
/// control verbs, the clock, the other controllers' gates into the engine), update (the engine fires), write
/// (journal, trace and send what the engine's outbox holds; publish the gates).
/// @note One thread, the engine thread, runs it; the control server's thread only posts verbs to it.
class Supervisor {
 public:
  /// `part`: when set, this supervisor runs one controller's part of a split cell (`config` is the part's).
  Supervisor(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err,
             const PartRole* part = nullptr);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  /// Runs the cell to its end: OK, REFUSED (its inputs) or FAULT (an unhandled alarm, devices that never came).
  Outcome run();

 private:
  bool start();
  void finish_resume();
  void raise_autostart();
  Outcome loop();
  void read();
  void write_outbox();
  void write(std::span<const engine::EngineEvent> events, std::size_t i);
  void on_alarm(const engine::AlarmEvent& e);
  void hold_for_remote_alarm(const std::string& alarm, const std::string& controller);
  /// Another controller of the split cell is lost (its DDS liveliness lapsed): raises `controller_lost.NAME`,
  /// which holds every device of this controller, its command kept, until it is acknowledged.
  void on_controller_lost(const std::string& controller);
  /// Holds every device (and the engine's time) while a `controller_lost.*` alarm is unacknowledged, and lets
  /// them go on once none is: the commands under way neither fail, time out nor go out again.
  void update_device_hold();
  [[nodiscard]] bool held_by_alarm() const;
  void make_room();
  void check_peers();
  void emergency_stop(const std::string& by);
  void stop_all_motion();
  [[nodiscard]] bool quiet() const;
  [[nodiscard]] bool work_waiting();
  void wait_for_work();
  void print_summary(Outcome outcome) const;

  Cell cell_;
  ControlVerbs verbs_;
  ServiceNotifier service_;  ///< systemd's view of a whole cell (a split cell's parts tell it nothing)
  /// The engine's time: the cell clock, standing still while the devices are held (so no held command times
  /// out, and the devices' times and the engine's agree).
  HeldClock engine_time_{cell_.clock};
  std::int64_t autostart_signal_ = -1;  ///< `start` while the autostart's pulse is up
  bool lower_autostart_ = false;
  bool more_to_fire_ = false;  ///< the last pass fired FIRINGS_PER_PASS: go on without waiting
  std::chrono::steady_clock::time_point next_peer_check_{};
  bool peer_check_due_ = false;  ///< an attach request is waiting: check peers without waiting for the period
  /// The command end the write phase is at: its place and what was said about it (for the alarm it raises).
  struct Ending {
    std::int64_t place = -1;
    std::string message;
  } ending_;
};

}  // namespace cellnet::runtime::detail
