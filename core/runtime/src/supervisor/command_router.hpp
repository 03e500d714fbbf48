// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one place where the engine's commands meet the devices' rings, and their statuses come back.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/layout.hpp"
#include "cellnet/ipc/message.hpp"
#include "supervisor/cell_log.hpp"
#include "supervisor/device_reports.hpp"
#include "supervisor/gate_seam.hpp"
#include "trace/cell_trace.hpp"

namespace cellnet::runtime::detail {

/// Sends the engine's commands to their devices and feeds what the devices say back into the engine: statuses,
/// signals (by DEVICE.NAME), samples, the answer about a resumed command. The engine owns which commands run; the
/// router keeps only which restored commands still wait for their device's word.
/// @note The engine thread only (it consumes every to_engine ring and produces every to_device ring).
class CommandRouter {
 public:
  /// One device as the router sees it: its name and its endpoint's rings (the channel outlives the router).
  struct Device {
    std::string name;
    ipc::EndpointChannel* channel = nullptr;
  };

  /// Routes between `engine` and `devices` (endpoint i is devices[i]); logs to `log`, traces to `trace`.
  CommandRouter(engine::Engine& engine, std::vector<Device> devices, const CellLog& log, CellTrace& trace);

  /// Follows another engine (a reload's): its net's actions are bound to the devices by name.
  void rebind(engine::Engine& engine);
  /// A part of a split cell forwards its devices' signals to the controllers that read them.
  void use_gates(GateSeam* gates) { gates_ = gates; }
  /// Called while a full ring makes a send wait (the supervisor's heartbeat).
  void while_waiting(std::function<void()> beat) { beat_ = std::move(beat); }

  /// The write phase's send: the command to its device's ring. One the ring cannot take within the back-pressure
  /// limit fails (its failed:PLACE takes over) and is counted.
  void send(const engine::CommandEvent& command);
  /// Tells every device `attached` says may be sent to, to stop its motion now (estop, a handled alarm).
  void stop_all_motion(const std::function<bool(ipc::EndpointId)>& attached);
  /// Tells the device of action place `p` to stop its motion: its command failed, and it is brought to rest
  /// before the net's next command reaches it.
  void stop_device_of(net::PlaceId p, const std::function<bool(ipc::EndpointId)>& attached);
  /// Tells every device `attached` says may be sent to, to hold its motion and its command (`held`), or to go on.
  void hold_all_motion(bool held, const std::function<bool(ipc::EndpointId)>& attached);
  /// Tells one (just attached) device to hold its motion and its command, or to go on.
  void hold_motion(ipc::EndpointId device, bool held);

  /// How a command sent outside the net stands.
  struct OutsideResult {
    bool ended = false;
    bool done = false;    ///< when ended: it ended well
    std::string message;  ///< when ended: what the device said
  };
  /// Sends device `device` a command outside the net (`cellnet teach`): its status never reaches the engine
  /// but is kept for outside_result. Returns its seq (from a range the engine never uses), 0 when the ring
  /// would not take it.
  std::uint64_t send_outside(std::size_t device, const ipc::Command& command);
  /// How outside command `seq` stands; null when it is not one (or was taken after it ended).
  [[nodiscard]] std::optional<OutsideResult> outside_result(std::uint64_t seq);
  /// The device index of `name`, if the cell has it.
  [[nodiscard]] std::optional<std::size_t> device_named(const std::string& name) const;

  /// The read phase: takes what every device sent into the engine, until the rings are empty (true) or the
  /// engine's outbox needs a drain first (false: call again after writing it out).
  bool drain();
  /// Resume: every command the restored engine runs waits for its device's answer about it.
  void restore_commands();
  /// True when every device answered since it last attached.
  [[nodiscard]] bool all_answered() const;
  /// Resume: a restored command whose device never answered fails (failed:PLACE decides what follows).
  void fail_unanswered();
  /// A device attached: asks it what became of its last command (answered with LastCommand).
  void ask_last_command(ipc::EndpointId endpoint);
  /// A device attached again after a loss: asks it about its last command and lowers DEVICE.lost.
  void device_attached(ipc::EndpointId endpoint);
  /// A device was lost (`reason`): what it sent is taken, its running commands fail, DEVICE.lost is raised.
  void device_lost(ipc::EndpointId endpoint, const std::string& reason);
  /// What was said about the end of command `seq` (its device's message, or why it failed without one); ""
  /// when nothing was. Taken once, by the write phase that traces its status.
  [[nodiscard]] std::string take_ending_message(std::uint64_t seq);

  /// The device index of each action of the engine's net.
  [[nodiscard]] std::span<const std::size_t> device_of_action() const { return device_of_action_; }
  /// The command device `endpoint` runs for the net now (place, seq), if any.
  [[nodiscard]] std::optional<std::pair<net::PlaceId, std::uint64_t>> command_of(ipc::EndpointId endpoint) const;
  /// Commands sent per device name.
  [[nodiscard]] const std::map<std::string, std::uint64_t>& commands_per_device() const { return commands_per_device_; }
  /// Resume: the journaled counts go on.
  void restore_counts(std::map<std::string, std::uint64_t> per_device) { commands_per_device_ = std::move(per_device); }
  /// Device signals the running net has no gate for.
  [[nodiscard]] std::uint64_t unknown_signals() const { return unknown_signals_; }
  /// Messages a full ring made the router drop.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(); }
  /// Samples and summaries the devices reported.
  [[nodiscard]] const DeviceReports& reports() const { return reports_; }
  /// Resume: the devices' summaries as the journal kept them.
  void restore_reports(const nlohmann::json& reports) { reports_.restore(reports); }

 private:
  void deliver(const engine::CommandEvent& command);
  void apply_status(const Device& device, const ipc::Status& status);
  /// Ends command `seq` of place `p` as its device (or its loss) says, keeping what was said for the trace.
  void end_command(net::PlaceId p, std::uint64_t seq, bool done, std::string_view message);
  void apply_signal(const Device& device, const ipc::Signal& signal);
  void record_sample(ipc::EndpointId endpoint, const ipc::Sample& sample);
  /// The values of `sample` that derived signals of the net compare go to the engine (DEVICE.SAMPLE[K]).
  void feed_derived_signals(const Device& device, const ipc::Sample& sample);
  void settle_restored_commands(ipc::EndpointId endpoint, const ipc::LastCommand& last);
  [[nodiscard]] std::size_t device_of_place(net::PlaceId p) const;
  bool send_to(ipc::EndpointId endpoint, const ipc::Message& message);
  void set_lost_signal(ipc::EndpointId endpoint, bool lost);

  engine::Engine* engine_;
  std::vector<Device> devices_;
  const CellLog& log_;
  CellTrace& trace_;
  GateSeam* gates_ = nullptr;
  std::function<void()> beat_;
  std::vector<std::size_t> device_of_action_;  ///< per action of the net: its device's index
  std::vector<std::string> action_params_;     ///< per action: its parameters in wire form (ipc::encode_params)
  std::vector<bool> answered_;                 ///< per device: it told us about its last command since it attached
  std::vector<std::uint64_t> unconfirmed_;     ///< restored commands whose device has not said what became of them
  std::map<std::string, std::uint64_t> commands_per_device_;
  std::map<std::uint64_t, std::string> ending_messages_;  ///< by command seq, until the write phase takes it
  std::map<std::uint64_t, OutsideResult> outside_;       ///< commands outside the net, by seq
  std::uint64_t outside_seq_ = 0;
  std::uint64_t unknown_signals_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  DeviceReports reports_;
  std::string signal_name_;  ///< scratch for DEVICE.NAME lookups
  ipc::MessageDecoder decoder_;
  std::unique_ptr<ipc::ReceivedFrame> frame_ = std::make_unique<ipc::ReceivedFrame>();
};

}  // namespace cellnet::runtime::detail
