// SPDX-License-Identifier: Apache-2.0
// sd_notify through libsystemd (Debian libsystemd-dev): readiness, the watchdog's pings and the stop.
#include "supervisor/service_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstdlib>

namespace cellnet::runtime::detail {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  // Half the interval, as sd_watchdog_enabled(3) advises: one late pass of the loop is not yet a hang.
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
    ping_period_ = std::chrono::microseconds(static_cast<std::int64_t>(usec / 2));
}

void ServiceNotifier::ready(const std::string& status) {
  if (!enabled_) return;
  sd_notify(0, ("READY=1\nSTATUS=" + status).c_str());
  next_ping_ = std::chrono::steady_clock::now();
  alive();
}

void ServiceNotifier::alive() {
  if (ping_period_ == std::chrono::steady_clock::duration::zero()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_ping_) return;
  next_ping_ = now + ping_period_;
  sd_notify(0, "WATCHDOG=1");
}

void ServiceNotifier::stopping() {
  if (enabled_) sd_notify(0, "STOPPING=1");
}

}  // namespace cellnet::runtime::detail
