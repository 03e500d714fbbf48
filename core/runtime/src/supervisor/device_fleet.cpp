// SPDX-License-Identifier: Apache-2.0
// Device threads and processes: started, adopted after a crash, lost, restarted, stopped.
#include "supervisor/device_fleet.hpp"

#include <signal.h>

#include <thread>

#include "cellnet/base/compiler_style.hpp"
#include "device/child_process.hpp"

namespace cellnet::runtime::detail {
namespace {

constexpr auto ATTACH_LIMIT = std::chrono::seconds(10);
// A lost process is restarted after this pause, so one that dies at once does not spin.
constexpr auto RESPAWN_PAUSE = std::chrono::milliseconds(200);
// A device process gets this long to stop in order before it is killed.
constexpr auto STOP_GRACE = std::chrono::milliseconds(2000);

}  // namespace

DeviceFleet::DeviceFleet(ipc::CellSegment& segment, std::vector<DeviceSlot> slots, std::string program,
                         std::string cell, std::chrono::milliseconds heartbeat_limit, bool resumed,
                         const CellLog& log, std::ostream& err, CellTrace& trace, std::string where)
    : segment_(segment),
      slots_(std::move(slots)),
      program_(std::move(program)),
      cell_(std::move(cell)),
      resumed_(resumed),
      log_(log),
      err_(err),
      trace_(trace),
      where_(std::move(where)),
      monitor_(segment, heartbeat_limit) {}

DeviceFleet::~DeviceFleet() {
  stop();
}

bool DeviceFleet::spawn(DeviceSlot& slot) {
  std::string error;
  const pid_t pid =
      spawn_child({program_, "device", "--cell", cell_, "--name", slot.name, "--plugin", slot.plugin}, error);
  if (pid < 0) {
    err_ << "device '" << slot.name << "': " << error << "\n";
    return false;
  }
  slot.pid = pid;
  slot.adopted = false;
  log_.line() << "device " << slot.name << " started as process " << pid << "\n";
  return true;
}

bool DeviceFleet::adopted_gone(const DeviceSlot& slot) const {
  // Not our child, so waitpid cannot tell: its liveness lock can.
  return ipc::lock_holder(segment_.fd(), 1 + slot.endpoint) == 0;
}

void DeviceFleet::adopt_surviving_processes() {
  // Resume: the device processes that outlived the crashed supervisor keep their endpoints; they re-attach.
  if (!resumed_ || segment_.origin() != ipc::SegmentOrigin::RESUMED) return;
  for (auto& d : slots_) {
    if (d.mode != DeviceMode::PROCESS) continue;
    const auto& record = segment_.layout().endpoints[d.endpoint].record;
    const auto state = static_cast<ipc::EndpointState>(record.state.load());
    if (state == ipc::EndpointState::LOST || state == ipc::EndpointState::ATTACH_REQUESTED) {
      d.pid = record.pid.load();
      d.adopted = true;
      log_.line() << "device " << d.name << " (process " << d.pid
                  << ") outlived the supervisor; waiting for it to re-attach\n";
    }
  }
}

bool DeviceFleet::failed_before_attaching(DeviceSlot& slot) {
  if (slot.host && !slot.host->failure().empty()) {
    err_ << slot.host->failure() << "\n";
    return true;
  }
  if (slot.pid <= 0 || slot.adopted) return false;
  const auto code = try_reap(slot.pid);
  if (!code) return false;
  // A process the dead supervisor started may attach after our adoption check: then ours, finding the
  // endpoint taken, exits, and the survivor is the device. (OFD locks name no owner: the holder's pid is the
  // one it wrote into the endpoint's record.)
  const bool held = ipc::lock_holder(segment_.fd(), 1 + slot.endpoint) != 0;
  const pid_t holder = segment_.layout().endpoints[slot.endpoint].record.pid.load();
  if (resumed_ && held && holder > 0 && holder != slot.pid) {
    log_.line() << "device " << slot.name << " (process " << holder
                << ") of the dead supervisor took the endpoint first; it serves the cell\n";
    slot.pid = holder;
    slot.adopted = true;
    return false;
  }
  err_ << "device '" << slot.name << "': its process exited before attaching (status " << *code << ")\n";
  slot.pid = -1;
  return true;
}

bool DeviceFleet::start(const std::function<void(ipc::EndpointId)>& attached,
                        const std::function<void()>& beat) {
  adopt_surviving_processes();
  for (auto& d : slots_) {
    if (d.host) d.host->start();
    if (d.mode == DeviceMode::PROCESS && !d.adopted && !spawn(d)) return false;
  }
  std::vector<bool> seen(slots_.size(), false);
  const auto started = std::chrono::steady_clock::now();
  const auto deadline = started + ATTACH_LIMIT;
  std::size_t count = 0;
  while (count < slots_.size() && std::chrono::steady_clock::now() < deadline) {
    beat();
    for (const auto& event : monitor_.poll()) {
      if (event.kind == ipc::PeerEventKind::ATTACHED && event.endpoint < seen.size() &&
          !seen[event.endpoint]) {
        seen[event.endpoint] = true;
        ++count;
        trace_.write(TraceKind::DEVICE, event.endpoint, {1});
        attached(event.endpoint);
      }
    }
    for (auto& d : slots_) {
      if (failed_before_attaching(d)) return false;
      if (d.adopted && !seen[d.endpoint] &&
          std::chrono::steady_clock::now() > started + std::chrono::seconds(1) && adopted_gone(d)) {
        log_.line(LogLevel::WARN) << "device " << d.name << " (process " << d.pid
                                  << ") died before re-attaching\n";
        d.adopted = false;
        if (!spawn(d)) return false;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (count < slots_.size()) {
    err_ << base::format_compiler_style({{where_}, "not every device attached within 10 s"}) << "\n";
    return false;
  }
  // A device raises its first signals (a sensor's present state) in its first step and beats after it: wait
  // for each one's first beat after all attached, so --until-idle never finds the net idle before the devices
  // have said what they see.
  const std::uint64_t all_attached_ns = ipc::monotonic_ns();
  for (const auto& d : slots_) {
    const auto& record = segment_.layout().endpoints[d.endpoint].record;
    while (record.last_heartbeat_ns.load() <= all_attached_ns &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return true;
}

std::vector<ipc::PeerEvent> DeviceFleet::poll() {
  auto events = monitor_.poll();
  for (const auto& event : events) {
    if (event.endpoint >= slots_.size()) continue;
    DeviceSlot& slot = slots_[event.endpoint];
    if (event.kind == ipc::PeerEventKind::LOST) {
      trace_.write(TraceKind::DEVICE, event.endpoint, {2});
      log_.line(LogLevel::WARN) << "device " << slot.name << " lost: " << event.reason << "\n";
      if (slot.pid > 0) {
        // Its process is gone or hung: make sure it is gone, then start a new one, which re-attaches.
        kill_and_reap(slot.pid);
        slot.pid = -1;
        slot.respawn_at = std::chrono::steady_clock::now() + RESPAWN_PAUSE;
      }
      ++lost_;
    } else if (event.kind == ipc::PeerEventKind::ATTACHED) {
      trace_.write(TraceKind::DEVICE, event.endpoint, {1});
    }
  }
  return events;
}

void DeviceFleet::respawn_lost() {
  const auto now = std::chrono::steady_clock::now();
  for (auto& d : slots_) {
    if (d.mode == DeviceMode::PROCESS && d.pid < 0 &&
        d.respawn_at != std::chrono::steady_clock::time_point{} && now >= d.respawn_at) {
      d.respawn_at = {};
      spawn(d);
    }
  }
}

void DeviceFleet::warn_of_new_counts() {
  for (auto& d : slots_) {
    const ipc::EndpointCounters now = segment_.layout().endpoints[d.endpoint].counters();
    if (now == d.counted) continue;
    d.counted = now;
    log_.line(LogLevel::WARN) << "warning: device " << d.name << ": " << now.signals_dropped
                              << " signals and " << now.samples_dropped
                              << " samples dropped (too large for the wire), " << now.malformed_frames
                              << " malformed frames and " << now.refused_messages
                              << " refused messages on its rings so far\n";
  }
}

void DeviceFleet::stop() {
  for (auto& d : slots_) {
    if (d.host) d.host->request_stop();
    if (d.pid > 0) ::kill(d.pid, SIGTERM);
  }
  for (auto& d : slots_) {
    if (d.host) d.host->join();
    if (d.pid <= 0) continue;
    if (d.adopted) {
      for (int i = 0; i < 200 && !adopted_gone(d); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!adopted_gone(d)) ::kill(d.pid, SIGKILL);
    } else {
      reap_within(d.pid, STOP_GRACE);
    }
    d.pid = -1;
  }
}

}  // namespace cellnet::runtime::detail
