// SPDX-License-Identifier: Apache-2.0
// Commands out to the devices' rings, statuses, signals and samples back into the engine.
#include "supervisor/command_router.hpp"

#include <algorithm>

#include "cellnet/engine/sample_feed.hpp"
#include "device/back_pressure.hpp"
#include "supervisor/last_command.hpp"

namespace cellnet::runtime::detail {

CommandRouter::CommandRouter(engine::Engine& engine, std::vector<Device> devices, const CellLog& log,
                             CellTrace& trace)
    : engine_(&engine),
      devices_(std::move(devices)),
      log_(log),
      trace_(trace),
      answered_(devices_.size(), true) {
  rebind(engine);
}

void CommandRouter::rebind(engine::Engine& engine) {
  engine_ = &engine;
  device_of_action_.clear();
  action_params_.clear();
  for (const auto& action : engine.net().actions) {
    // (Checked against the devices before anything runs; a part's mirror places name other parts' devices,
    // and never send.)
    const auto it = std::find_if(devices_.begin(), devices_.end(),
                                 [&](const Device& d) { return d.name == action.device; });
    device_of_action_.push_back(it == devices_.end() ? 0 : static_cast<std::size_t>(it - devices_.begin()));
    action_params_.push_back(ipc::encode_params(action.params));
  }
}

std::size_t CommandRouter::device_of_place(net::PlaceId p) const {
  return device_of_action_[static_cast<std::size_t>(engine_->net().place_action[p])];
}

bool CommandRouter::send_to(ipc::EndpointId endpoint, const ipc::Message& message) {
  return send_or_drop(devices_[endpoint].channel->to_device, message, dropped_, [this] {
    if (beat_) beat_();  // the devices stop their motion when the supervisor falls silent
    return true;
  });
}

void CommandRouter::send(const engine::CommandEvent& command) {
  ++commands_per_device_[engine_->net().actions[command.action].device];
  deliver(command);
}

void CommandRouter::deliver(const engine::CommandEvent& command) {
  const net::CompiledNet& net = engine_->net();
  const net::ActionBinding& action = net.actions[command.action];
  const std::size_t device = device_of_action_[command.action];
  // By name: a device never looks into the net, so a hot reload needs nothing from it.
  const ipc::Command wire{command.command_seq, net.place_ids[command.place],  action.command, action.program,
                          action.positions,    action_params_[command.action]};
  if (send_to(static_cast<ipc::EndpointId>(device), wire)) return;
  log_.line(LogLevel::WARN) << "device " << devices_[device].name << " drains nothing: command "
                            << command.command_seq << " could not be sent; it fails (place "
                            << net.place_ids[command.place] << ")\n";
  end_command(command.place, command.command_seq, false,
              "device " + devices_[device].name + " drains nothing");
}

namespace {
/// Outside commands count down from the top of the seq range: the engine counts up from 1 and never gets there.
constexpr std::uint64_t OUTSIDE_SEQ_TOP = ~std::uint64_t{0};
}  // namespace

std::uint64_t CommandRouter::send_outside(std::size_t device, const ipc::Command& command) {
  ipc::Command wire = command;
  wire.command_id = OUTSIDE_SEQ_TOP - outside_seq_++;
  if (!send_to(static_cast<ipc::EndpointId>(device), wire)) return 0;
  outside_[wire.command_id] = OutsideResult{};
  return wire.command_id;
}

std::optional<CommandRouter::OutsideResult> CommandRouter::outside_result(std::uint64_t seq) {
  const auto it = outside_.find(seq);
  if (it == outside_.end()) return std::nullopt;
  OutsideResult result = it->second;
  if (result.ended) outside_.erase(it);
  return result;
}

std::optional<std::size_t> CommandRouter::device_named(const std::string& name) const {
  const auto it = std::find_if(devices_.begin(), devices_.end(), [&](const Device& d) { return d.name == name; });
  if (it == devices_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - devices_.begin());
}

void CommandRouter::end_command(net::PlaceId p, std::uint64_t seq, bool done, std::string_view message) {
  if (!engine_->report_status(p, done ? engine::CommandStatus::DONE : engine::CommandStatus::FAILED, seq))
    return;
  if (!message.empty()) ending_messages_[seq].assign(message);
}

std::string CommandRouter::take_ending_message(std::uint64_t seq) {
  const auto it = ending_messages_.find(seq);
  if (it == ending_messages_.end()) return {};
  std::string message = std::move(it->second);
  ending_messages_.erase(it);
  return message;
}

void CommandRouter::stop_all_motion(const std::function<bool(ipc::EndpointId)>& attached) {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (attached(static_cast<ipc::EndpointId>(i))) send_to(static_cast<ipc::EndpointId>(i), ipc::Stop{});
  }
}

void CommandRouter::hold_all_motion(bool held, const std::function<bool(ipc::EndpointId)>& attached) {
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (attached(static_cast<ipc::EndpointId>(i))) hold_motion(static_cast<ipc::EndpointId>(i), held);
  }
}

void CommandRouter::hold_motion(ipc::EndpointId device, bool held) {
  if (held) {
    send_to(device, ipc::Hold{});
  } else {
    send_to(device, ipc::Continue{});
  }
}

void CommandRouter::stop_device_of(net::PlaceId p, const std::function<bool(ipc::EndpointId)>& attached) {
  if (engine_->net().place_action[p] < 0) return;
  const auto device = static_cast<ipc::EndpointId>(device_of_place(p));
  if (attached(device)) send_to(device, ipc::Stop{});
}

bool CommandRouter::drain() {
  ipc::Message message;
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    const Device& d = devices_[i];
    for (;;) {
      if (engine_->needs_drain()) return false;  // the next message could overfill the outbox
      if (ipc::receive(d.channel->to_engine, *frame_, decoder_, message) != ipc::ReceiveStatus::OK) break;
      if (const auto* status = std::get_if<ipc::Status>(&message)) {
        apply_status(d, *status);
      } else if (const auto* signal = std::get_if<ipc::Signal>(&message)) {
        apply_signal(d, *signal);
      } else if (const auto* sample = std::get_if<ipc::Sample>(&message)) {
        record_sample(static_cast<ipc::EndpointId>(i), *sample);
      } else if (const auto* last = std::get_if<ipc::LastCommand>(&message)) {
        settle_restored_commands(static_cast<ipc::EndpointId>(i), *last);
      }
    }
  }
  return true;
}

void CommandRouter::apply_status(const Device& device, const ipc::Status& status) {
  if (status.kind == ipc::StatusKind::PROGRESS) return;
  const std::uint64_t seq = status.command_id;
  if (const auto outside = outside_.find(seq); outside != outside_.end()) {
    outside->second = OutsideResult{true, status.kind == ipc::StatusKind::DONE, std::string(status.message)};
    return;
  }
  const auto place = engine_->place_of_command(seq);
  if (place < 0) return;  // a status of a command the net no longer waits for (late, repeated, abandoned)
  const auto p = static_cast<net::PlaceId>(place);
  const bool done = status.kind == ipc::StatusKind::DONE;
  if (const auto u = std::find(unconfirmed_.begin(), unconfirmed_.end(), seq); u != unconfirmed_.end()) {
    // A restored command whose end the device kept for us (it came while no supervisor listened).
    unconfirmed_.erase(u);
    log_.line() << "device " << device.name << " " << (done ? "finished" : "failed") << " command " << seq
                << " meanwhile (place " << engine_->net().place_ids[p] << ")\n";
  }
  end_command(p, seq, done, status.message);
}

void CommandRouter::apply_signal(const Device& device, const ipc::Signal& signal) {
  // A device names its signals locally; the net that runs now knows them as DEVICE.NAME.
  signal_name_.assign(device.name).append(".").append(signal.name);
  const bool value = signal.value != 0.0;
  const bool forwarded = gates_ != nullptr && gates_->forward_device_signal(signal_name_, value);
  if (const auto s = engine_->net().find_signal(signal_name_); s >= 0) {
    engine_->set_signal(static_cast<net::SignalId>(s), value);
  } else if (!forwarded) {
    ++unknown_signals_;
  }
}

void CommandRouter::record_sample(ipc::EndpointId endpoint, const ipc::Sample& sample) {
  const CellClock& clock = log_.clock();
  const double time_s =
      (static_cast<double>(sample.time_ns) - static_cast<double>(clock.origin_ns())) * 1e-9 * clock.scale();
  const std::uint32_t id =
      reports_.record(devices_[endpoint].name, std::string(sample.name), sample.values, time_s);
  trace_.sample(id, sample.time_ns, endpoint, sample.values);
  feed_derived_signals(devices_[endpoint], sample);
}

void CommandRouter::feed_derived_signals(const Device& device, const ipc::Sample& sample) {
  if (engine_->net().samples.empty()) return;
  signal_name_.assign(device.name).append(".").append(sample.name);
  engine::feed_sample(*engine_, signal_name_, sample.values);
}

void CommandRouter::restore_commands() {
  for (const net::PlaceId p : engine_->running_commands())
    unconfirmed_.push_back(engine_->running_command(p));
}

bool CommandRouter::all_answered() const {
  return std::all_of(answered_.begin(), answered_.end(), [](bool a) { return a; });
}

void CommandRouter::settle_restored_commands(ipc::EndpointId endpoint, const ipc::LastCommand& last) {
  answered_[endpoint] = true;
  const net::CompiledNet& net = engine_->net();
  for (auto it = unconfirmed_.begin(); it != unconfirmed_.end();) {
    const auto place = engine_->place_of_command(*it);
    if (place >= 0 && device_of_place(static_cast<net::PlaceId>(place)) != endpoint) {
      ++it;
      continue;
    }
    const std::uint64_t seq = *it;
    it = unconfirmed_.erase(it);
    if (place < 0) continue;  // ended or abandoned meanwhile
    const auto p = static_cast<net::PlaceId>(place);
    const auto verdict = judge_restored_command(seq, last);
    log_.line() << "device " << devices_[endpoint].name << " " << verdict.why << " (place "
                << net.place_ids[p] << ")\n";
    using Kind = CommandVerdict::Kind;
    if (verdict.kind == Kind::SEND_AGAIN) {
      const auto action = static_cast<std::uint32_t>(net.place_action[p]);
      deliver(engine::CommandEvent{p, action, seq, engine_->now()});  // sent again, not a new command
    }
    if (verdict.kind == Kind::DONE || verdict.kind == Kind::FAILED) {
      end_command(p, seq, verdict.kind == Kind::DONE,
                  "device " + devices_[endpoint].name + " " + verdict.why);
    }
  }
}

void CommandRouter::fail_unanswered() {
  for (const std::uint64_t seq : std::exchange(unconfirmed_, {})) {
    const auto place = engine_->place_of_command(seq);
    if (place < 0) continue;
    const auto p = static_cast<net::PlaceId>(place);
    // A device that does not answer cannot say what became of its command: the net's failed:PLACE decides.
    log_.line(LogLevel::WARN) << "device " << devices_[device_of_place(p)].name
                              << " did not say what became of command " << seq << ": it fails\n";
    engine_->report_status(p, engine::CommandStatus::FAILED, seq);
  }
}

void CommandRouter::ask_last_command(ipc::EndpointId endpoint) {
  if (endpoint >= devices_.size()) return;
  answered_[endpoint] = false;
  send_to(endpoint, ipc::AskLastCommand{});
}

void CommandRouter::device_attached(ipc::EndpointId endpoint) {
  if (endpoint >= devices_.size()) return;
  ask_last_command(endpoint);
  set_lost_signal(endpoint, false);
}

void CommandRouter::device_lost(ipc::EndpointId endpoint, const std::string& reason) {
  if (endpoint >= devices_.size()) return;
  drain();
  // Its running commands will not end: they fail, so the net's failed:PLACE handling takes over.
  for (const net::PlaceId p : engine_->running_commands()) {
    if (device_of_place(p) != endpoint) continue;
    end_command(p, engine_->running_command(p), false,
                "device " + devices_[endpoint].name + " lost: " + reason);
  }
  set_lost_signal(endpoint, true);
}

void CommandRouter::set_lost_signal(ipc::EndpointId endpoint, bool lost) {
  if (auto s = engine_->net().find_signal(devices_[endpoint].name + ".lost"); s >= 0) {
    engine_->set_signal(static_cast<net::SignalId>(s), lost);
  }
}

std::optional<std::pair<net::PlaceId, std::uint64_t>> CommandRouter::command_of(
    ipc::EndpointId endpoint) const {
  std::optional<std::pair<net::PlaceId, std::uint64_t>> found;
  for (const net::PlaceId p : engine_->running_commands()) {
    if (device_of_place(p) == endpoint) found = std::pair{p, engine_->running_command(p)};
  }
  return found;
}

}  // namespace cellnet::runtime::detail
