// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hosts one device plugin on its own thread, talking to the engine only through its endpoint rings.

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/plugin_host/plugin_library.hpp"
#include "device/held_clock.hpp"

namespace cellnet::runtime::detail {

/// The cell's clock: seconds since the cell started, times the world's time scale.
class CellClock {
 public:
  explicit CellClock(double scale) : start_(std::chrono::steady_clock::now()), scale_(scale) {}
  /// The clock of a cell started at `origin_ns` on the steady clock (CLOCK_MONOTONIC: the same in every process).
  CellClock(std::int64_t origin_ns, double scale)
      : start_(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(origin_ns))), scale_(scale) {}
  [[nodiscard]] double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() * scale_;
  }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] std::int64_t origin_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(start_.time_since_epoch()).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
  double scale_;
};

/// How many ends of commands a device keeps to send again after a re-attach.
inline constexpr std::size_t RECENT_STATUSES = 64;

/// One device: the plugin instance, its thread, its endpoint. It knows nothing of the net: a command carries its
/// names and parameters and a signal goes out by the device's own name, so a hot reload needs nothing from it.
/// @note Built and configured on the engine thread; its loop runs on its own thread; request_stop/estop from any.
class DeviceHost {
 public:
  DeviceHost(std::string name, std::unique_ptr<plugin::PluginLibrary> library, std::map<std::string, std::string> params,
             ipc::CellSegment& segment, ipc::EndpointId endpoint, const CellClock& clock, double step_period_s);
  ~DeviceHost();
  DeviceHost(const DeviceHost&) = delete;
  DeviceHost& operator=(const DeviceHost&) = delete;

  /// Creates, configures and activates the device; returns "" or why it was refused (naming the library).
  std::string configure();
  /// Starts the device's thread, which attaches to the endpoint and serves commands.
  void start();
  /// Serves on the calling thread until request_stop() or, in a device process, until the cell's segment is gone.
  void run();
  /// In a device process: stop the plugin's motion when the supervisor is silent longer than `limit`, and
  /// outlive it, waiting for a supervisor of the cell to take the segment over (a resumed one) to re-attach.
  void follow_supervisor(std::chrono::milliseconds limit) { follow_limit_ = limit; }
  /// Reads and writes the shared variables of `table`, as writer `holder_id`, instead of the segment's as its
  /// endpoint: a split cell's controllers share one table (in the cell's own segment). Before start().
  void use_variables(ipc::CellVariables& table, ipc::EndpointId holder_id) {
    variables_ = &table;
    holder_id_ = holder_id;
  }
  /// Asks the thread to deactivate the device and end.
  void request_stop() noexcept { stopping_.store(true); }
  /// Waits for the thread.
  void join();

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] ipc::EndpointId endpoint() const { return endpoint_; }
  /// Messages dropped because the engine drained nothing within the back-pressure limit.
  [[nodiscard]] std::uint64_t messages_dropped() const { return messages_dropped_.load(); }
  /// Why the thread ended early ("" while it runs or after a clean stop).
  [[nodiscard]] std::string failure() const;

 private:
  void loop();
  void push(const ipc::Message& message);
  void serve(const ipc::Command& command);
  /// The segment cell of a variable named exactly or by its unique `/NAME` suffix, or -1.
  [[nodiscard]] int variable_cell(const char* name) const;
  void answer_last_command();
  [[nodiscard]] bool supervisor_silent() const;
  void watch_supervisor();
  void reattach();
  /// Hold: the plugin's time stands still and it is not stepped, so its motion and its command wait where they
  /// are; Continue: both go on. (A plugin of a real robot would need a feed hold of its own: see README.)
  void hold_motion(bool held);
  /// Sends what the host kept for the engine (signal values, last command ends) into fresh rings.
  /// @note With push_mutex_ held.
  void send_kept();
  [[nodiscard]] bool cell_gone();
  /// The endpoint's record in the segment, where the host counts what it drops (the supervisor reads it there,
  /// also of a device in its own process).
  [[nodiscard]] ipc::EndpointRecord& record() { return segment_.layout().endpoints[endpoint_].record; }

  /// The end of a command as kept for a re-attach: the status with its own copy of the device's message.
  struct KeptStatus {
    std::uint64_t seq;
    ipc::StatusKind kind;
    std::string message;
    /// The status to send again (its message a view of ours).
    [[nodiscard]] ipc::Status status() const { return {seq, kind, 0.0F, message}; }
  };

  std::string name_;
  std::unique_ptr<plugin::PluginLibrary> library_;
  std::map<std::string, std::string> params_;
  ipc::CellSegment& segment_;
  ipc::CellVariables* variables_;  ///< the segment's, or a split cell's shared table
  ipc::EndpointId holder_id_;      ///< who this device is to variables_: its endpoint, or its id in a split cell
  ipc::EndpointId endpoint_;
  const CellClock& clock_;
  HeldClock time_{clock_};  ///< the plugin's time: the cell clock, standing still while the engine holds us
  std::chrono::microseconds step_period_;
  cellnet_host host_{};
  void* device_ = nullptr;
  std::unique_ptr<ipc::EndpointHandle> handle_;
  std::mutex push_mutex_;  ///< a plugin may report from its own threads; the ring has one producer
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> messages_dropped_{0};  ///< messages a full to_engine ring made us drop
  std::chrono::milliseconds follow_limit_{0};  ///< 0: an in-process device, which shares its supervisor's fate
  bool halted_ = false;                        ///< stop() was called for the supervisor's silence
  std::uint64_t attaches_ = 0;
  std::map<std::string, double, std::less<>> last_signal_;  ///< by the device's name; sent again after a re-attach
  /// The last ends of commands, sent again after every re-attach: one emitted while no supervisor listened,
  /// or pushed into the rings of a supervisor that died (a take-over resets them), would reach no one else.
  /// The supervisor ignores the end of a command it does not wait for, so a repeat is harmless.
  std::deque<KeptStatus> recent_statuses_;
  std::chrono::steady_clock::time_point next_gone_check_{};
  mutable std::mutex failure_mutex_;
  std::string failure_;
  std::thread thread_;
};

}  // namespace cellnet::runtime::detail
