// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The C++ layer over device_abi.h: derive from Device, register with CELLNET_REGISTER_DEVICE.

#include <concepts>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "cellnet/plugin/device_abi.h"
#include "cellnet/plugin/params.hpp"

namespace cellnet::plugin {

/// One command that ends at a due time on the cell's clock: the shape of timers and of stand-in devices.
class TimedCommand {
 public:
  /// Starts command `seq`, due at `due` (cell seconds).
  void start(std::uint64_t seq, double due) {
    seq_ = seq;
    due_ = due;
  }
  [[nodiscard]] bool running() const { return seq_ != 0; }
  /// When the command is due at `now`: forgets it and returns its seq; otherwise 0.
  std::uint64_t take_due(double now) { return seq_ != 0 && now >= due_ ? cancel() : 0; }
  /// Forgets the running command and returns its seq (0 when none ran).
  std::uint64_t cancel() {
    const std::uint64_t seq = seq_;
    seq_ = 0;
    return seq;
  }

 private:
  std::uint64_t seq_ = 0;
  double due_ = 0;
};

/// A command as the C++ layer sees it (a copy: it outlives take_command).
struct Command {
  std::uint64_t seq = 0;
  std::string place;
  std::string command;
  std::string program;
  std::string positions;
  Params params;
};

/// The host's functions, wrapped.
class Host {
 public:
  explicit Host(const cellnet_host* host) : host_(host) {}
  /// Reports the status of a command. @note safe from any thread of the plugin.
  void status(std::uint64_t seq, cellnet_status_kind kind, double progress = 0, const std::string& message = {}) const {
    host_->emit_status(host_->context, seq, kind, progress, message.empty() ? nullptr : message.c_str());
  }
  /// Sets the net signal DEVICE.NAME. @note safe from any thread of the plugin.
  void signal(const std::string& name, double value) const { host_->emit_signal(host_->context, name.c_str(), value); }
  /// Records sensor values for tracing.
  void sample(const std::string& name, const std::vector<double>& values) const {
    host_->emit_sample(host_->context, name.c_str(), values.data(), values.size());
  }
  /// Reads a shared variable; -1 when it does not exist.
  int read(const std::string& name, double* values, std::size_t count) const {
    return host_->read_variable(host_->context, name.c_str(), values, count);
  }
  /// Writes a shared variable; false when refused (the device does not hold the variable's mutex place).
  bool write(const std::string& name, const double* values, std::size_t count) const {
    return host_->write_variable(host_->context, name.c_str(), values, count) == 0;
  }
  void log(int level, const std::string& message) const { host_->log(host_->context, level, message.c_str()); }
  /// The cell's clock in seconds.
  [[nodiscard]] double now() const { return host_->now(host_->context); }

 private:
  const cellnet_host* host_;
};

/// Base class of a device written in C++. Exceptions never leave the plugin: the registration turns them
/// into CELLNET_ERROR with the message logged. A device declares its parameters with a static
/// `std::span<const ParamSpec> parameters()`; the registration gives the table to the host (describe_params),
/// which then refuses a misspelt or ill-typed parameter before configure is called.
class Device {
 public:
  Device(Host host, std::string name) : host_(host), name_(std::move(name)) {}
  virtual ~Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  /// Reads the device's parameters; returns false with `error` set to refuse them.
  virtual bool configure(const Params& /*params*/, std::string& /*error*/) { return true; }
  virtual cellnet_result activate() { return CELLNET_OK; }
  virtual cellnet_result deactivate() { return CELLNET_OK; }
  /// Starts a command; report its end with done() or failed(). Must not block.
  virtual cellnet_result start(const Command& command) = 0;
  /// Advances the device; called cyclically. Must not block.
  virtual cellnet_result step(double /*now*/) { return CELLNET_OK; }
  /// Stops all motion at once.
  virtual void stop() {}

  /// Called by the registration: records the command, then calls start().
  cellnet_result take(const Command& command) {
    last_seq_ = command.seq;
    last_state_ = CELLNET_COMMAND_RUNNING;
    return start(command);
  }
  [[nodiscard]] cellnet_command_state last_command(std::uint64_t& seq) const {
    seq = last_seq_;
    return last_state_;
  }
  /// Logs an exception that the registration caught at the C boundary.
  void report_exception(const char* what) const noexcept {
    try {
      host_.log(3, name_ + ": " + what);
    } catch (...) {
    }
  }

 protected:
  /// Ends command `seq` well.
  void done(std::uint64_t seq) { finish(seq, CELLNET_COMMAND_DONE, CELLNET_STATUS_DONE, {}); }
  /// Ends command `seq` with a failure the net can handle (`failed:PLACE`).
  void failed(std::uint64_t seq, const std::string& why) {
    finish(seq, CELLNET_COMMAND_FAILED, CELLNET_STATUS_FAILED, why);
  }
  [[nodiscard]] const Host& host() const { return host_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  void finish(std::uint64_t seq, cellnet_command_state state, cellnet_status_kind kind, const std::string& why) {
    if (seq == last_seq_) last_state_ = state;
    host_.status(seq, kind, 1.0, why);
  }

  Host host_;
  std::string name_;
  std::uint64_t last_seq_ = 0;
  cellnet_command_state last_state_ = CELLNET_COMMAND_NONE;
};

/// A device class that declares its parameter table.
template <typename T>
concept DeclaresParams = requires {
  { T::parameters() } -> std::convertible_to<std::span<const ParamSpec>>;
};

namespace detail {

/// T's declared parameters in the C ABI's form, built once; nullptr when it cannot be built.
template <typename T>
const cellnet_param_table* param_table() noexcept {
  try {
    static const std::vector<cellnet_param_spec> specs = [] {
      std::vector<cellnet_param_spec> out;
      for (const ParamSpec& spec : std::span<const ParamSpec>(T::parameters())) out.push_back(to_c_spec(spec));
      return out;
    }();
    static const cellnet_param_table table{sizeof(cellnet_param_spec), static_cast<std::uint32_t>(specs.size()),
                                           specs.data()};
    return &table;
  } catch (...) {
    return nullptr;
  }
}

inline Params to_params(const cellnet_param* params, std::size_t count) {
  Params out;
  for (std::size_t i = 0; i < count; ++i) out[params[i].key ? params[i].key : ""] = params[i].value ? params[i].value : "";
  return out;
}

inline void copy_error(const std::string& message, char* error, std::size_t size) {
  if (error == nullptr || size == 0) return;
  std::snprintf(error, size, "%s", message.c_str());
}

/// Runs `body`; an exception becomes CELLNET_ERROR with its message logged (none may cross the C ABI).
template <typename Body>
cellnet_result guarded(void* device, Body body) noexcept {
  auto& d = *static_cast<Device*>(device);
  try {
    return body(d);
  } catch (const std::exception& e) {
    d.report_exception(e.what());
  } catch (...) {
    d.report_exception("unknown exception");
  }
  return CELLNET_ERROR;
}

/// The C table for a Device subclass.
template <typename T>
cellnet_device_api make_api(const char* kind) {
  cellnet_device_api api{};
  api.abi_version = CELLNET_DEVICE_ABI_VERSION;
  api.size = sizeof(cellnet_device_api);
  api.kind = kind;
  api.create = [](const cellnet_host* host, const char* name) noexcept -> void* {
    try {
      return static_cast<Device*>(new T(Host(host), name ? name : ""));
    } catch (...) {
      return nullptr;
    }
  };
  api.destroy = [](void* device) noexcept { delete static_cast<Device*>(device); };
  api.configure = [](void* device, const cellnet_param* params, std::size_t count, char* error,
                     std::size_t error_size) noexcept {
    try {
      std::string why;
      if (static_cast<Device*>(device)->configure(to_params(params, count), why)) return CELLNET_OK;
      copy_error(why.empty() ? "configure refused the parameters" : why, error, error_size);
    } catch (const std::exception& e) {
      copy_error(e.what(), error, error_size);
    } catch (...) {
      copy_error("configure threw", error, error_size);
    }
    return CELLNET_ERROR;
  };
  api.activate = [](void* device) noexcept { return guarded(device, [](Device& d) { return d.activate(); }); };
  api.deactivate = [](void* device) noexcept { return guarded(device, [](Device& d) { return d.deactivate(); }); };
  api.take_command = [](void* device, const cellnet_command* c) noexcept {
    return guarded(device, [c](Device& d) {
      Command command;
      command.seq = c->seq;
      command.place = c->place ? c->place : "";
      command.command = c->command ? c->command : "";
      command.program = c->program ? c->program : "";
      command.positions = c->positions ? c->positions : "";
      command.params = to_params(c->params, c->param_count);
      return d.take(command);
    });
  };
  api.step = [](void* device, double now) noexcept { return guarded(device, [now](Device& d) { return d.step(now); }); };
  api.stop = [](void* device) noexcept {
    try {
      static_cast<Device*>(device)->stop();
    } catch (...) {
    }
  };
  api.last_command = [](void* device, std::uint64_t* seq) noexcept {
    std::uint64_t s = 0;
    const auto state = static_cast<Device*>(device)->last_command(s);
    if (seq) *seq = s;
    return state;
  };
  if constexpr (DeclaresParams<T>) api.describe_params = &param_table<T>;
  return api;
}

}  // namespace detail
}  // namespace cellnet::plugin

/// Exports the entry function of a plugin whose device is `CLASS` (a cellnet::plugin::Device), of kind `KIND`.
#define CELLNET_REGISTER_DEVICE(CLASS, KIND)                                                     \
  extern "C" __attribute__((visibility("default"))) const cellnet_device_api* cellnet_device_entry(void) { \
    static const cellnet_device_api api = ::cellnet::plugin::detail::make_api<CLASS>(KIND);     \
    return &api;                                                                                \
  }
