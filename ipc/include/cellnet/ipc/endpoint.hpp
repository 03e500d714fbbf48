// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file One attach and liveness protocol, both halves: a device attaches to an endpoint (EndpointHandle) and the
/// engine answers, watches and loses it (PeerMonitor).
///
/// A device takes an open-file-description lock on byte 1 + i of the segment file for endpoint i and holds it
/// while it lives; the engine tests it (lock_holder) without taking it. The kernel drops the lock when the
/// process dies, whatever its pid is reused for. A hung device keeps its lock: the heartbeat in its
/// EndpointRecord tells that apart.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/layout.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// The lock byte of the segment's creator.
inline constexpr std::size_t creator_lock_byte = 0;
/// The lock byte of endpoint id.
constexpr std::size_t endpoint_lock_byte(EndpointId id) noexcept { return 1 + std::size_t{id}; }

/// Takes (F_OFD_SETLK) a write lock on one byte of fd; false when another open file description holds it.
/// @note Any thread; a system call; never blocks.
bool take_lock(int fd, std::size_t byte_index) noexcept;

/// Which process holds the liveness lock at byte index of fd, or 0 when nobody does (F_OFD_GETLK).
/// @note Any thread; a system call; does not take the lock.
std::int32_t lock_holder(int fd, std::size_t byte_index) noexcept;

/// A device's attachment to one endpoint: holds the endpoint's liveness lock for as long as it lives.
class EndpointHandle {
 public:
  /// Attaches to endpoint id of the segment as name and waits (up to timeout) until the engine has reset the
  /// rings and answered ATTACHED. Refuses when a live process holds the endpoint.
  /// @note The device's thread; blocks until the engine's PeerMonitor::poll() answers.
  static Result<EndpointHandle> attach(CellSegment& segment, EndpointId id, std::string_view name,
                                       std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

  EndpointHandle(EndpointHandle&&) noexcept;
  EndpointHandle& operator=(EndpointHandle&&) noexcept;
  ~EndpointHandle();

  /// The ring this device produces into.
  [[nodiscard]] EndpointRing& to_engine() noexcept { return channel_->to_engine; }
  /// The ring this device consumes from.
  [[nodiscard]] EndpointRing& to_device() noexcept { return channel_->to_device; }
  /// Records a heartbeat.
  /// @note The device's threads; one relaxed store; real-time safe.
  void beat() noexcept {
    channel_->record.last_heartbeat_ns.store(monotonic_ns(), std::memory_order_relaxed);
  }
  /// True while the engine still serves this attachment (same generation, ATTACHED). When it turns false (the
  /// engine lost us, or a resumed supervisor took over), destroy this handle and attach again.
  /// @note Any thread of the device.
  [[nodiscard]] bool connected() const noexcept;
  /// The generation the engine attached us under.
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  /// Detaches cleanly (the destructor does it too).
  void detach() noexcept;

 private:
  EndpointHandle(EndpointChannel* channel, int lock_fd, std::uint64_t generation) noexcept
      : channel_(channel), lock_fd_(lock_fd), generation_(generation) {}
  EndpointChannel* channel_ = nullptr;
  int lock_fd_ = -1;
  std::uint64_t generation_ = 0;
};

/// What happened to a peer since the last poll.
enum class PeerEventKind {
  ATTACHED,  ///< a device attached (or came back); its rings were reset under a new generation
  LOST,      ///< its process died (lock released) or it stopped beating for longer than the limit
  DETACHED,  ///< it detached cleanly (EndpointHandle destroyed)
};

/// One peer event.
struct PeerEvent {
  PeerEventKind kind = PeerEventKind::ATTACHED;
  EndpointId endpoint = 0;
  std::int32_t pid = 0;
  std::uint64_t generation = 0;
  bool returned = false;  ///< ATTACHED after an earlier LOST
  std::string reason;     ///< for LOST: "process 123 exited" or "no heartbeat for 520 ms (hung after 500 ms)"
};

/// The engine side of peer liveness: answers attach requests, detects dead and hung peers.
class PeerMonitor {
 public:
  /// Watches every endpoint of the segment; heartbeat_limit 0 disables the heartbeat check (a live peer is
  /// lost as hung after hung_limit()).
  explicit PeerMonitor(CellSegment& segment,
                       std::chrono::milliseconds heartbeat_limit = std::chrono::milliseconds(100)) noexcept
      : segment_(&segment), heartbeat_limit_(heartbeat_limit) {}

  /// Checks every endpoint once; returns what changed. Drain a LOST endpoint's to_engine ring before the next
  /// poll: a device that comes back gets both rings reset.
  /// @note The engine thread only (it is the rings' reset authority); a system call per attached endpoint.
  std::vector<PeerEvent> poll();

  /// True when the endpoint is ATTACHED (the engine may send to it).
  [[nodiscard]] bool attached(EndpointId id) const noexcept;

  /// Heartbeat limits a live peer may stay silent before it is called hung and lost: a loaded machine can
  /// starve a device's thread for more than one limit, and on a shop floor that false alarm stops the cell.
  static constexpr int HUNG_LIMITS = 5;
  /// The silence after which a live peer is lost as hung (HUNG_LIMITS heartbeat limits).
  [[nodiscard]] std::chrono::milliseconds hung_limit() const noexcept { return heartbeat_limit_ * HUNG_LIMITS; }

 private:
  CellSegment* segment_;
  std::chrono::milliseconds heartbeat_limit_;
  bool was_lost_[max_endpoints] = {};
  bool was_attached_[max_endpoints] = {};
};

}  // namespace cellnet::ipc
