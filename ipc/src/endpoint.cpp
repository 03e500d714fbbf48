// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/endpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>
#include <utility>

#include "cellnet/ipc/names.hpp"
#include "errno_text.hpp"

namespace cellnet::ipc {

namespace {

/// A write lock on one byte, the form of every liveness lock.
struct flock one_byte_lock(std::size_t byte_index) noexcept {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = static_cast<off_t>(byte_index);
  lock.l_len = 1;
  return lock;
}

}  // namespace

bool take_lock(int fd, std::size_t byte_index) noexcept {
  struct flock lock = one_byte_lock(byte_index);
  return fcntl(fd, F_OFD_SETLK, &lock) == 0;
}

std::int32_t lock_holder(int fd, std::size_t byte_index) noexcept {
  struct flock lock = one_byte_lock(byte_index);
  if (fcntl(fd, F_OFD_GETLK, &lock) != 0 || lock.l_type == F_UNLCK) {
    return 0;
  }
  return lock.l_pid;  // -1 for OFD locks: "held, no single owner"; callers treat any non-zero as alive
}

Result<EndpointHandle> EndpointHandle::attach(CellSegment& segment, EndpointId id, std::string_view name,
                                              std::chrono::milliseconds timeout) {
  if (id >= max_endpoints) {
    return Error{ErrorCode::INVALID_ARGUMENT, "endpoint " + std::to_string(id) + " out of range (at most " +
                                                  std::to_string(max_endpoints) + ")"};
  }
  // Our own open file description, so that our lock is ours even when the segment's descriptor is shared.
  const std::string path = segment_path(segment.name());
  const int lock_fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (lock_fd < 0) {
    return Error{ErrorCode::SYSTEM, detail::errno_text("cannot open " + path, errno)};
  }
  EndpointChannel& channel = segment.layout().endpoints[id];
  if (!take_lock(lock_fd, endpoint_lock_byte(id))) {
    ::close(lock_fd);
    return Error{ErrorCode::ALREADY_RUNNING, "endpoint " + std::to_string(id) + " of segment '" +
                                                 segment.name() + "' is attached by a running process (pid " +
                                                 std::to_string(channel.record.pid.load()) + ")"};
  }
  EndpointRecord& record = channel.record;
  const std::size_t length = std::min(name.size(), sizeof record.name - 1);
  std::memset(record.name, 0, sizeof record.name);
  name.copy(record.name, length);
  record.pid.store(getpid(), std::memory_order_relaxed);
  record.last_heartbeat_ns.store(monotonic_ns(), std::memory_order_relaxed);
  const std::uint64_t before = record.generation.load(std::memory_order_acquire);
  record.state.store(static_cast<std::uint32_t>(EndpointState::ATTACH_REQUESTED), std::memory_order_release);
  segment.layout().engine_doorbell.ring();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (record.state.load(std::memory_order_acquire) == static_cast<std::uint32_t>(EndpointState::ATTACHED) &&
        record.generation.load(std::memory_order_acquire) != before) {
      return EndpointHandle(&channel, lock_fd, record.generation.load(std::memory_order_acquire));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  record.state.store(static_cast<std::uint32_t>(EndpointState::FREE), std::memory_order_release);
  ::close(lock_fd);
  return Error{ErrorCode::TIMEOUT, "the supervisor of segment '" + segment.name() +
                                       "' did not accept endpoint " + std::to_string(id) + " within " +
                                       std::to_string(timeout.count()) + " ms"};
}

EndpointHandle::EndpointHandle(EndpointHandle&& other) noexcept
    : channel_(std::exchange(other.channel_, nullptr)),
      lock_fd_(std::exchange(other.lock_fd_, -1)),
      generation_(other.generation_) {}

EndpointHandle& EndpointHandle::operator=(EndpointHandle&& other) noexcept {
  if (this != &other) {
    detach();
    channel_ = std::exchange(other.channel_, nullptr);
    lock_fd_ = std::exchange(other.lock_fd_, -1);
    generation_ = other.generation_;
  }
  return *this;
}

EndpointHandle::~EndpointHandle() {
  detach();
}

bool EndpointHandle::connected() const noexcept {
  return channel_ != nullptr &&
         channel_->record.state.load(std::memory_order_acquire) ==
             static_cast<std::uint32_t>(EndpointState::ATTACHED) &&
         channel_->record.generation.load(std::memory_order_acquire) == generation_;
}

void EndpointHandle::detach() noexcept {
  if (channel_ == nullptr) {
    return;
  }
  if (connected()) {
    channel_->record.state.store(static_cast<std::uint32_t>(EndpointState::FREE), std::memory_order_release);
  }
  ::close(lock_fd_);  // drops the liveness lock
  channel_ = nullptr;
  lock_fd_ = -1;
}

std::vector<PeerEvent> PeerMonitor::poll() {
  std::vector<PeerEvent> events;
  SegmentLayout& layout = segment_->layout();
  const std::uint64_t now = monotonic_ns();
  for (std::size_t i = 0; i < max_endpoints; ++i) {
    EndpointChannel& channel = layout.endpoints[i];
    EndpointRecord& record = channel.record;
    const auto state = static_cast<EndpointState>(record.state.load(std::memory_order_acquire));
    const auto id = static_cast<EndpointId>(i);
    if (state == EndpointState::ATTACH_REQUESTED) {
      channel.to_engine.reset();
      channel.to_device.reset();
      const std::uint64_t generation = record.generation.fetch_add(1, std::memory_order_acq_rel) + 1;
      record.last_heartbeat_ns.store(now, std::memory_order_relaxed);
      record.state.store(static_cast<std::uint32_t>(EndpointState::ATTACHED), std::memory_order_release);
      events.push_back({PeerEventKind::ATTACHED, id, record.pid.load(), generation, was_lost_[i], {}});
      was_lost_[i] = false;
      was_attached_[i] = true;
      continue;
    }
    if (state == EndpointState::FREE && was_attached_[i]) {
      was_attached_[i] = false;
      events.push_back({PeerEventKind::DETACHED, id, record.pid.load(), record.generation.load(), false, {}});
      continue;
    }
    if (state != EndpointState::ATTACHED) {
      continue;
    }
    std::string reason;
    const std::int32_t pid = record.pid.load(std::memory_order_relaxed);
    if (lock_holder(segment_->fd(), endpoint_lock_byte(id)) == 0) {
      reason = "process " + std::to_string(pid) + " exited";
    } else if (heartbeat_limit_.count() > 0) {
      // The process lives (it holds its lock), so silence means hung or merely slow: only a silence of several
      // limits calls it hung. A death needs no heartbeat; it is seen at once through the lock above.
      const std::uint64_t beat = record.last_heartbeat_ns.load(std::memory_order_relaxed);
      const std::uint64_t hung_ns = static_cast<std::uint64_t>(hung_limit().count()) * 1000000ULL;
      if (now > beat && now - beat > hung_ns) {
        reason = "no heartbeat for " + std::to_string((now - beat) / 1000000ULL) + " ms (hung after " +
                 std::to_string(hung_limit().count()) + " ms)";
      }
    }
    if (!reason.empty()) {
      std::uint32_t expected = static_cast<std::uint32_t>(EndpointState::ATTACHED);
      // The engine keeps the to_engine ring as it is, so that every committed message can still be read.
      if (record.state.compare_exchange_strong(expected, static_cast<std::uint32_t>(EndpointState::LOST),
                                               std::memory_order_acq_rel)) {
        was_lost_[i] = true;
        was_attached_[i] = false;
        events.push_back({PeerEventKind::LOST, id, pid, record.generation.load(), false, std::move(reason)});
      }
    }
  }
  return events;
}

bool PeerMonitor::attached(EndpointId id) const noexcept {
  return id < max_endpoints &&
         segment_->layout().endpoints[id].record.state.load(std::memory_order_acquire) ==
             static_cast<std::uint32_t>(EndpointState::ATTACHED);
}

}  // namespace cellnet::ipc
