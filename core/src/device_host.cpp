// The in-process device host: plugin calls on one thread, commands in and statuses out through the rings.
#include "detail/device_host.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <vector>

namespace cellnet::core::detail {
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
      endpoint_(endpoint),
      clock_(clock),
      step_period_(static_cast<std::int64_t>(step_period_s * 1e6)) {
  host_.context = this;
  host_.emit_status = [](void* c, std::uint64_t seq, cellnet_status_kind kind, double progress, const char*) {
    ipc::Status status;
    status.command_id = static_cast<std::uint32_t>(seq);
    status.kind = kind == CELLNET_STATUS_DONE     ? ipc::StatusKind::DONE
                  : kind == CELLNET_STATUS_FAILED ? ipc::StatusKind::FAILED
                                                  : ipc::StatusKind::PROGRESS;
    status.progress = static_cast<float>(progress);
    self(c)->push(status);
  };
  host_.emit_signal = [](void* c, const char* signal, double value) {
    DeviceHost& host = *self(c);
    // A device names its signals locally; the supervisor looks up DEVICE.NAME in the net it runs now.
    const std::string_view local = signal ? signal : "";
    if (local.empty() || local.size() > ipc::max_command_name) {
      host.signals_dropped_.fetch_add(1);
      return;
    }
    host.push(ipc::Signal{0, ipc::SignalKind::NUMBER, value, local});
  };
  host_.emit_sample = [](void* c, const char* sample, const double* values, std::size_t count) {
    DeviceHost& host = *self(c);
    const std::string_view sample_name = sample ? sample : "";
    if (sample_name.size() > ipc::max_sample_name || count > ipc::max_sample_values || (values == nullptr && count > 0)) {
      host.samples_dropped_.fetch_add(1);
      return;
    }
    host.push(ipc::Sample{0, ipc::monotonic_ns(), std::span<const double>(values, count), sample_name});
  };
  host_.read_variable = [](void* c, const char* variable, double* values, std::size_t count) -> int {
    DeviceHost& host = *self(c);
    auto& vars = host.segment_.layout().variables;
    const int cell = host.variable_cell(variable);
    if (cell < 0) return -1;
    // The cell copies at most its own size; the device knows its variable's shape.
    vars.read(cell, std::span(reinterpret_cast<std::byte*>(values), count * sizeof(double)));
    return static_cast<int>(count);
  };
  host_.write_variable = [](void* c, const char* variable, const double* values, std::size_t count) -> int {
    DeviceHost& host = *self(c);
    auto& vars = host.segment_.layout().variables;
    const int cell = host.variable_cell(variable);
    if (cell < 0) return -1;
    const auto status = vars.write(cell, host.endpoint_,
                                   std::span(reinterpret_cast<const std::byte*>(values), count * sizeof(double)));
    return status == ipc::VariableWriteStatus::OK ? 0 : -1;
  };
  host_.log = [](void* c, int level, const char* message) {
    static const char* const LEVELS[] = {"debug", "info", "warning", "error"};
    std::cerr << "device " << self(c)->name_ << " [" << LEVELS[std::clamp(level, 0, 3)] << "]: "
              << (message ? message : "") << "\n";
  };
  host_.now = [](void* c) { return self(c)->clock_.now(); };
}

int DeviceHost::variable_cell(const char* name) const {
  // A device names a variable exactly or by its last part (`subgoal` for `to_station/subgoal`).
  const auto index = net_->find_variable(name ? name : "");
  if (index < 0) return -1;
  return segment_.layout().variables.find(net_->variables[static_cast<std::size_t>(index)].name);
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
  if (!handle_) return;
  // A full ring is back-pressure: wait for the engine to drain it rather than drop a status.
  while (ipc::send(handle_->to_engine(), message) == ipc::PushStatus::FULL) {
    if (stopping_.load()) return;
    segment_.layout().engine_doorbell.ring();  // the engine drains faster when it is awake
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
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
    push(ipc::Status{command.command_id, ipc::StatusKind::FAILED, 1, 0.0F});
  }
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
  }
  const auto& api = library_->api();
  ipc::MessageDecoder decoder;
  auto frame = std::make_unique<ipc::ReceivedFrame>();
  const pid_t supervisor = segment_.layout().header.creator_pid.load();
  const bool own_process = supervisor != getpid();
  auto next_check = std::chrono::steady_clock::now();
  while (!stopping_.load()) {
    ipc::Message message;
    while (ipc::receive(handle_->to_device(), *frame, decoder, message) == ipc::ReceiveStatus::OK) {
      if (const auto* command = std::get_if<ipc::Command>(&message)) {
        serve(*command);
      } else if (const auto* signal = std::get_if<ipc::Signal>(&message); signal && signal->signal_id == STOP_SIGNAL_ID) {
        api.stop(device_);
      }
    }
    // A device in its own process stops its motion on its own when the supervisor is gone.
    if (own_process && std::chrono::steady_clock::now() >= next_check) {
      next_check = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
      if (kill(supervisor, 0) != 0 && errno == ESRCH) {
        std::cerr << "device " << name_ << ": supervisor (pid " << supervisor << ") is gone; stopping\n";
        api.stop(device_);
        break;
      }
    }
    if (api.step(device_, clock_.now()) == CELLNET_ERROR) {
      std::cerr << "device " << name_ << ": step() failed\n";
    }
    handle_->beat();
    // Sleeps on the ring's own futex, which the engine's push wakes: a command is served at once, and the
    // device is still stepped every step period while none comes.
    handle_->to_device().wait_for_message(ipc::cell_wait_policy, std::chrono::steady_clock::now() + step_period_);
  }
  api.deactivate(device_);
  std::lock_guard lock(push_mutex_);
  handle_.reset();
}

}  // namespace cellnet::core::detail
