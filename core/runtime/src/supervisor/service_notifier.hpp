// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a cell run as a systemd service tells its service manager (sd_notify): ready, alive, stopping.

#include <chrono>
#include <string>

namespace cellnet::runtime::detail {

/// The cell's notifications to systemd (`Type=notify`, `WatchdogSec=`). Without NOTIFY_SOCKET (not started by
/// a service manager) every call does nothing.
/// @note The engine thread calls it. Each call sends at most one datagram and never waits for an answer.
class ServiceNotifier {
 public:
  /// Reads NOTIFY_SOCKET and the watchdog interval (WATCHDOG_USEC) from the environment.
  ServiceNotifier();
  /// READY=1 with a status line: the control socket listens, so the live verbs answer from now on.
  void ready(const std::string& status);
  /// WATCHDOG=1, at most twice per watchdog interval: called from every pass of the engine loop, so a loop
  /// that hangs stops the pings and systemd restarts the cell.
  void alive();
  /// STOPPING=1: an orderly stop has begun.
  void stopping();
  /// True when a service manager listens (NOTIFY_SOCKET is set).
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  bool enabled_ = false;
  std::chrono::steady_clock::duration ping_period_{};  ///< zero: no watchdog
  std::chrono::steady_clock::time_point next_ping_{};
};

}  // namespace cellnet::runtime::detail
