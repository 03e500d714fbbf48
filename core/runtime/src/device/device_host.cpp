// SPDX-License-Identifier: Apache-2.0
// The in-process device host: plugin calls on one thread, commands in and statuses out through the rings.
#include "device/device_host.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <vector>

#include "cellnet/ipc/names.hpp"
#include "device/back_pressure.hpp"

namespace cellnet::runtime::detail {
namespace {

DeviceHost* self(void* context) { return static_cast<DeviceHost*>(context); }

}  // namespace

DeviceHost::DeviceHost(std::string name, std::unique_ptr<plugin::PluginLibrary> library,
                       std::map<std::string, std::string> params, ipc::CellSegment& segment, ipc::EndpointId endpoint,
                       const CellClock& clock, double step_period_s)
    : name_(std::move(name)),
      library_(std::move(library)),
      params_(std::move(params)),
      segment_(segment),
      variables_(&segment.layout().variables),
      holder_id_(endpoint),
      endpoint_(endpoint),
      clock_(clock),
      step_period_(static_cast<std::int64_t>(step_period_s * 1e6)) {
  host_.context = this;
  host_.emit_status = [](void* c, std::uint64_t seq, cellnet_status_kind kind, double progress, const char* message) {
    ipc::Status status;
    status.command_id = seq;
    status.kind = kind == CELLNET_STATUS_DONE     ? ipc::StatusKind::DONE
                  : kind == CELLNET_STATUS_FAILED ? ipc::StatusKind::FAILED
                                                  : ipc::StatusKind::PROGRESS;
    status.progress = static_cast<float>(progress);
    status.message = message ? message : "";  // the encoder cuts it to what the wire carries
    self(c)->push(status);
  };
  host_.emit_signal = [](void* c, const char* signal, double value) {
    DeviceHost& host = *self(c);
    // A device names its signals locally; the supervisor looks up DEVICE.NAME in the net it runs now.
    const std::string_view local = signal ? signal : "";
    if (local.empty() || local.size() > ipc::max_command_name) {
      host.record().signals_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    host.push(ipc::Signal{ipc::SignalKind::NUMBER, value, local});
  };
  host_.emit_sample = [](void* c, const char* sample, const double* values, std::size_t count) {
    DeviceHost& host = *self(c);
    const std::string_view sample_name = sample ? sample : "";
    if (sample_name.size() > ipc::max_sample_name || count > ipc::max_sample_values || (values == nullptr && count > 0)) {
      host.record().samples_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    host.push(ipc::Sample{ipc::monotonic_ns(), std::span<const double>(values, count), sample_name});
  };
  host_.read_variable = [](void* c, const char* variable, double* values, std::size_t count) -> int {
    DeviceHost& host = *self(c);
    auto& vars = *host.variables_;
    const int cell = host.variable_cell(variable);
    if (cell < 0) return -1;
    // The cell copies at most its own size; the device knows its variable's shape.
    vars.read(cell, std::span(reinterpret_cast<std::byte*>(values), count * sizeof(double)));
    return static_cast<int>(count);
  };
  host_.write_variable = [](void* c, const char* variable, const double* values, std::size_t count) -> int {
    DeviceHost& host = *self(c);
    auto& vars = *host.variables_;
    const int cell = host.variable_cell(variable);
    if (cell < 0) return -1;
    const auto status = vars.write(cell, host.holder_id_,
                                   std::span(reinterpret_cast<const std::byte*>(values), count * sizeof(double)));
    return status == ipc::VariableWriteStatus::OK ? 0 : -1;
  };
  host_.log = [](void* c, int level, const char* message) {
    static const char* const LEVELS[] = {"debug", "info", "warning", "error"};
    // One write per line: device processes share the supervisor's stderr, and their lines must not mix.
    std::cerr << ("device " + self(c)->name_ + " [" + LEVELS[std::clamp(level, 0, 3)] + "]: " +
                  (message ? message : "") + "\n");
  };
  host_.now = [](void* c) { return self(c)->time_.now(); };
}

int DeviceHost::variable_cell(const char* name) const {
  // A device names a variable exactly or by its last part (`subgoal` for `to_station/subgoal`). The segment's
  // table is the one truth (a device holds no net), so the suffix is looked up there, and must be unique.
  const auto& vars = *variables_;
  const std::string_view wanted = name ? name : "";
  if (wanted.empty()) return -1;
  if (const int exact = vars.find(wanted); exact >= 0) return exact;
  int found = -1;
  for (std::size_t i = 0; i < vars.capacity; ++i) {
    const int cell = static_cast<int>(i);
    const std::string_view full = vars.name(cell);
    if (full.size() > wanted.size() && full.ends_with(wanted) && full[full.size() - wanted.size() - 1] == '/' &&
        vars.find(full) == cell) {
      if (found >= 0) return -1;  // ambiguous: two subnets' variables of that name
      found = cell;
    }
  }
  return found;
}

DeviceHost::~DeviceHost() {
  request_stop();
  join();
  if (device_ != nullptr) library_->api().destroy(device_);
}

std::string DeviceHost::configure() {
  const auto& api = library_->api();
  device_ = api.create(&host_, name_.c_str());
  if (device_ == nullptr) return library_->path() + ": create() failed for device '" + name_ + "'";
  std::vector<cellnet_param> params;
  for (const auto& [k, v] : params_) params.push_back(cellnet_param{k.c_str(), v.c_str()});
  char error[512] = {};
  if (api.configure(device_, params.data(), params.size(), error, sizeof error) != CELLNET_OK) {
    return library_->path() + ": device '" + name_ + "' refused its configuration: " + error;
  }
  if (api.activate(device_) != CELLNET_OK) return library_->path() + ": device '" + name_ + "' failed to activate";
  return {};
}

void DeviceHost::start() { thread_ = std::thread([this] { loop(); }); }

void DeviceHost::run() { loop(); }

void DeviceHost::join() {
  if (thread_.joinable()) thread_.join();
}

std::string DeviceHost::failure() const {
  std::lock_guard lock(failure_mutex_);
  return failure_;
}

void DeviceHost::push(const ipc::Message& message) {
  std::lock_guard lock(push_mutex_);
  if (const auto* signal = std::get_if<ipc::Signal>(&message)) last_signal_[std::string(signal->name)] = signal->value;
  if (const auto* status = std::get_if<ipc::Status>(&message); status && status->kind != ipc::StatusKind::PROGRESS) {
    // Kept for a supervisor that takes over: a device running several commands at once can name only its
    // last one when asked, so the ends of the others must not be lost. Without a supervisor no command
    // starts, so the few that end meanwhile fit.
    recent_statuses_.push_back({status->command_id, status->kind, std::string(ipc::status_message_prefix(status->message))});
    if (recent_statuses_.size() > RECENT_STATUSES) recent_statuses_.pop_front();
  }
  // Without a supervisor, statuses are kept above and signals by last_signal_; nothing else would reach anyone.
  if (!handle_ || (follow_limit_.count() > 0 && !handle_->connected())) return;
  // A full ring is back-pressure: wait (bounded) for the engine to drain it, unless it is silent or we stop. A
  // status dropped here is not lost for good: recent_statuses_ sends it again after the next attach.
  send_or_drop(handle_->to_engine(), message, messages_dropped_, [this] {
    segment_.layout().engine_doorbell.ring();  // the engine drains faster when it is awake
    return !stopping_.load() && !supervisor_silent();
  });
  // The engine sleeps on one doorbell for all its rings, not on this ring's own futex.
  segment_.layout().engine_doorbell.ring();
}

void DeviceHost::serve(const ipc::Command& command) {
  // The views point into the ring's frame; the plugin gets NUL-terminated copies for the call.
  const std::string place(command.place);
  const std::string name(command.command);
  const std::string program(command.program);
  const std::string positions(command.position);
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string_view rest = command.params;
  std::string_view key;
  std::string_view value;
  while (ipc::next_param(rest, key, value)) pairs.emplace_back(key, value);
  std::vector<cellnet_param> params;
  for (const auto& [k, v] : pairs) params.push_back(cellnet_param{k.c_str(), v.c_str()});
  const cellnet_command c{command.command_id, place.c_str(),     name.c_str(),  program.c_str(),
                          positions.c_str(),  params.data(), params.size()};
  if (library_->api().take_command(device_, &c) != CELLNET_OK) {
    push(ipc::Status{command.command_id, ipc::StatusKind::FAILED, 0.0F, "the device refused the command"});
  }
}

void DeviceHost::answer_last_command() {
  std::uint64_t seq = 0;
  const auto state = library_->api().last_command(device_, &seq);
  push(ipc::LastCommand{seq, static_cast<std::uint8_t>(state), attaches_ <= 1});
}

bool DeviceHost::supervisor_silent() const {
  if (follow_limit_.count() <= 0) return false;
  const std::uint64_t beat = segment_.layout().header.supervisor_beat_ns.load(std::memory_order_relaxed);
  const std::uint64_t now = ipc::monotonic_ns();
  return now > beat && now - beat > static_cast<std::uint64_t>(follow_limit_.count()) * 1000000ULL;
}

void DeviceHost::watch_supervisor() {
  if (!supervisor_silent()) {
    halted_ = false;
    return;
  }
  if (halted_) return;
  halted_ = true;
  const std::uint64_t beat = segment_.layout().header.supervisor_beat_ns.load(std::memory_order_relaxed);
  std::cerr << ("device " + name_ + ": supervisor silent for " + std::to_string((ipc::monotonic_ns() - beat) / 1000000ULL) +
                " ms (limit " + std::to_string(follow_limit_.count()) + " ms): stopping its motion\n");
  library_->api().stop(device_);
}

void DeviceHost::reattach() {
  if (handle_) {
    std::cerr << ("device " + name_ + ": the supervisor let go of endpoint " + std::to_string(endpoint_) +
                  "; waiting for a supervisor of the cell to attach to\n");
    std::lock_guard lock(push_mutex_);
    handle_.reset();
  }
  // Only a live supervisor answers an attach request; a resumed one took the segment over and holds its lock.
  if (ipc::lock_holder(segment_.fd(), 0) == 0) return;
  auto attached = ipc::EndpointHandle::attach(segment_, endpoint_, name_, std::chrono::milliseconds(2000));
  if (!attached) return;  // tried again on the next turn
  std::lock_guard lock(push_mutex_);
  handle_ = std::make_unique<ipc::EndpointHandle>(std::move(attached.value()));
  ++attaches_;
  std::cerr << ("device " + name_ + ": re-attached to the cell under generation " + std::to_string(handle_->generation()) +
                "\n");
  // The supervisor that held us is gone: the one that took over holds again if it has to.
  hold_motion(false);
  send_kept();
}

void DeviceHost::send_kept() {
  // The rings are new: the engine hears every signal's latest value (also those raised in activate(), before
  // the first attach) and, before the answer about the last command, the last ends of commands.
  for (const auto& [name, value] : last_signal_) {
    (void)ipc::send(handle_->to_engine(), ipc::Signal{ipc::SignalKind::NUMBER, value, name});
  }
  for (const auto& kept : recent_statuses_) (void)ipc::send(handle_->to_engine(), kept.status());
  segment_.layout().engine_doorbell.ring();
}

bool DeviceHost::cell_gone() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_gone_check_) return false;
  next_gone_check_ = now + std::chrono::milliseconds(200);
  // A fresh start removes the stale segment and makes a new one; a clean stop removes it. Either way no
  // supervisor will take ours over again.
  struct stat named {};
  struct stat ours {};
  if (::stat(ipc::segment_path(segment_.name()).c_str(), &named) != 0) return true;
  return ::fstat(segment_.fd(), &ours) == 0 && (named.st_ino != ours.st_ino || named.st_dev != ours.st_dev);
}

void DeviceHost::loop() {
  auto attached = ipc::EndpointHandle::attach(segment_, endpoint_, name_, std::chrono::milliseconds(5000));
  if (!attached) {
    std::lock_guard lock(failure_mutex_);
    failure_ = "device '" + name_ + "' could not attach: " + attached.error().message;
    return;
  }
  {
    std::lock_guard lock(push_mutex_);
    handle_ = std::make_unique<ipc::EndpointHandle>(std::move(attached.value()));
    ++attaches_;
    send_kept();
  }
  const auto& api = library_->api();
  ipc::MessageDecoder decoder;
  auto frame = std::make_unique<ipc::ReceivedFrame>();
  const bool follows = follow_limit_.count() > 0;
  while (!stopping_.load()) {
    if (follows) {
      // A device in its own process outlives its supervisor, as a robot outlives a crashed cell controller:
      // it stops its motion when the supervisor falls silent and serves the one that takes the cell over.
      watch_supervisor();
      if (!handle_ || !handle_->connected()) reattach();
      if ((!handle_ || halted_) && cell_gone()) {
        std::cerr << ("device " + name_ + ": the cell's segment is gone (stopped, or started afresh); exiting\n");
        break;
      }
    }
    ipc::Message message;
    while (handle_ && ipc::receive(handle_->to_device(), *frame, decoder, message) == ipc::ReceiveStatus::OK) {
      if (const auto* command = std::get_if<ipc::Command>(&message)) {
        serve(*command);
      } else if (std::holds_alternative<ipc::Stop>(message)) {
        api.stop(device_);
      } else if (std::holds_alternative<ipc::AskLastCommand>(message)) {
        answer_last_command();
      } else if (std::holds_alternative<ipc::Hold>(message)) {
        hold_motion(true);
      } else if (std::holds_alternative<ipc::Continue>(message)) {
        hold_motion(false);
      }
    }
    if (!time_.held() && api.step(device_, time_.now()) == CELLNET_ERROR) {
      std::cerr << "device " << name_ << ": step() failed\n";
    }
    if (handle_) {
      handle_->beat();
      // Sleeps on the ring's own futex, which the engine's push wakes: a command is served at once, and the
      // device is still stepped every step period while none comes.
      handle_->to_device().wait_for_message(ipc::cell_wait_policy, std::chrono::steady_clock::now() + step_period_);
    } else {
      std::this_thread::sleep_for(step_period_);
    }
  }
  api.deactivate(device_);
  std::lock_guard lock(push_mutex_);
  handle_.reset();
}

void DeviceHost::hold_motion(bool held) {
  if (held ? !time_.hold() : !time_.release()) return;
  std::cerr << ("device " + name_ +
                (held ? ": holding its motion and its command (the cell's engine holds the cell)\n"
                      : ": the hold is over: going on with its command\n"));
}

}  // namespace cellnet::runtime::detail
