#include "cellnet/ipc/cell_segment.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/interprocess/exceptions.hpp>
#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <thread>
#include <utility>

namespace cellnet::ipc {
namespace bip = boost::interprocess;

struct CellSegment::Mapping {
  bip::shared_memory_object object;
  bip::mapped_region region;
};

namespace {

constexpr std::size_t creator_lock_byte = 0;
constexpr std::size_t endpoint_lock_byte(EndpointId id) {
  return 1 + id;
}

std::string hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string errno_text(const char* what, int error) {
  return std::string(what) + ": " + std::strerror(error);
}

bool valid_name_part(std::string_view part) {
  if (part.empty() || part.size() > 64) {
    return false;
  }
  for (const char c : part) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) {
      return false;
    }
  }
  return true;
}

/// Takes (F_OFD_SETLK) a write lock on one byte; false when another open file description holds it.
bool take_lock(int fd, std::size_t byte_index) noexcept {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = static_cast<off_t>(byte_index);
  lock.l_len = 1;
  return fcntl(fd, F_OFD_SETLK, &lock) == 0;
}

/// What is wrong with a header for this build, or empty.
std::string check_header(const SegmentHeader& header, std::size_t mapped_size, std::string_view name) {
  const std::string prefix = "segment '" + std::string(name) + "' ";
  if (mapped_size < sizeof(SegmentHeader)) {
    return prefix + "is " + std::to_string(mapped_size) + " bytes, too small to be a cellnet segment";
  }
  if (header.magic != segment_magic) {
    return prefix + "is not a cellnet segment (magic " + hex(header.magic) + ", expected " +
           hex(segment_magic) + ")";
  }
  std::string differs;
  if (header.layout_version != segment_layout_version) {
    differs += "layout version " + std::to_string(header.layout_version) +
               " (this build: " + std::to_string(segment_layout_version) + ")";
  }
  if (header.layout_hash != layout_hash) {
    differs += std::string(differs.empty() ? "" : ", ") + "layout hash " + hex(header.layout_hash) +
               " (this build: " + hex(layout_hash) + ")";
  }
  if (header.total_size != sizeof(SegmentLayout) || mapped_size < sizeof(SegmentLayout)) {
    differs += std::string(differs.empty() ? "" : ", ") + "size " + std::to_string(header.total_size) +
               " (this build: " + std::to_string(sizeof(SegmentLayout)) + ")";
  }
  if (!differs.empty()) {
    return prefix + "was made by a different build of cellnet: " + differs;
  }
  return {};
}

Result<std::unique_ptr<CellSegment::Mapping>> open_existing(const std::string& name, bip::mode_t mode) {
  try {
    auto mapping = std::make_unique<CellSegment::Mapping>();
    mapping->object = bip::shared_memory_object(bip::open_only, name.c_str(), mode);
    bip::offset_t size = 0;
    if (!mapping->object.get_size(size) || size <= 0) {
      return Error{ErrorCode::MISMATCH, "segment '" + name + "' is empty (its creator died while making it)"};
    }
    mapping->region = bip::mapped_region(mapping->object, mode);
    return mapping;
  } catch (const bip::interprocess_exception& error) {
    if (error.get_error_code() == bip::not_found_error) {
      return Error{ErrorCode::NO_SUCH_CELL, "no segment '" + name + "' (is the cell running?)"};
    }
    if (error.get_error_code() == bip::security_error) {
      return Error{ErrorCode::SYSTEM, "segment '" + name + "': permission denied"};
    }
    return Error{ErrorCode::SYSTEM, "segment '" + name + "': " + error.what()};
  }
}

}  // namespace

std::string segment_name(std::string_view cell, std::string_view controller) {
  if (const auto dot = cell.find('.'); controller.empty() && dot != std::string_view::npos) {
    return segment_name(cell.substr(0, dot), cell.substr(dot + 1));  // `CELL.CONTROLLER`: one part of a split cell
  }
  if (!valid_name_part(cell) || (!controller.empty() && !valid_name_part(controller))) {
    return {};
  }
  std::string name = "cellnet." + std::string(cell);
  if (!controller.empty()) {
    name += "." + std::string(controller);
  }
  return name;
}

std::string control_socket_path(std::string_view segment) {
  return "/dev/shm/" + std::string(segment) + ".sock";
}

std::string world_object_name(std::string_view cell) { return "cellnet-world." + std::string(cell); }

std::int32_t lock_holder(int fd, std::size_t byte_index) noexcept {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = static_cast<off_t>(byte_index);
  lock.l_len = 1;
  lock.l_pid = 0;
  if (fcntl(fd, F_OFD_GETLK, &lock) != 0 || lock.l_type == F_UNLCK) {
    return 0;
  }
  return lock.l_pid;  // -1 for OFD locks: "held, no single owner"; callers treat any non-zero as alive
}

CellSegment::CellSegment(std::unique_ptr<Mapping> mapping, std::string name, bool owns_name)
    : mapping_(std::move(mapping)),
      layout_(static_cast<SegmentLayout*>(mapping_->region.get_address())),
      name_(std::move(name)),
      owns_name_(owns_name) {}

CellSegment::CellSegment(CellSegment&&) noexcept = default;
CellSegment& CellSegment::operator=(CellSegment&&) noexcept = default;

CellSegment::~CellSegment() {
  if (mapping_ && owns_name_) {
    bip::shared_memory_object::remove(name_.c_str());  // the control server removes its own socket
  }
}

int CellSegment::fd() const noexcept {
  return mapping_ ? mapping_->object.get_mapping_handle().handle : -1;
}

bool CellSegment::remove(std::string_view name) noexcept {
  return bip::shared_memory_object::remove(std::string(name).c_str());
}

Result<CellSegment> CellSegment::create(const SegmentOptions& options) {
  prepare_process_for_rings();
  if (options.name.empty() || options.name.find('/') != std::string::npos) {
    return Error{ErrorCode::INVALID_ARGUMENT, "invalid segment name '" + options.name + "'"};
  }
  SegmentOrigin origin = SegmentOrigin::CREATED;
  std::string note;
  for (int attempt = 0; attempt < 3; ++attempt) {
    // 1. Make it exclusively; if that works there was nothing before us.
    try {
      auto mapping = std::make_unique<Mapping>();
      mapping->object = bip::shared_memory_object(bip::create_only, options.name.c_str(), bip::read_write,
                                                  bip::permissions(static_cast<int>(options.mode)));
      const int fd = mapping->object.get_mapping_handle().handle;
      if (!take_lock(fd, creator_lock_byte)) {
        return Error{ErrorCode::SYSTEM,
                     errno_text(("segment '" + options.name + "': liveness lock").c_str(), errno)};
      }
      mapping->object.truncate(static_cast<bip::offset_t>(sizeof(SegmentLayout)));
      mapping->region = bip::mapped_region(mapping->object, bip::read_write);
      auto* layout = new (mapping->region.get_address()) SegmentLayout();
      SegmentHeader& header = layout->header;
      header.magic = segment_magic;
      header.layout_version = segment_layout_version;
      header.layout_hash = layout_hash;
      header.total_size = sizeof(SegmentLayout);
      header.creator_pid.store(getpid(), std::memory_order_relaxed);
      header.generation.store(1, std::memory_order_relaxed);
      header.supervisor_beat_ns.store(monotonic_ns(), std::memory_order_relaxed);
      options.cell.copy(header.cell_name, std::min(options.cell.size(), sizeof header.cell_name - 1));
      for (EndpointChannel& channel : layout->endpoints) {
        channel.record.generation.store(1, std::memory_order_relaxed);
      }
      header.ready.store(1, std::memory_order_release);
      CellSegment segment(std::move(mapping), options.name, true);
      segment.origin_ = origin;
      segment.origin_note_ = note;
      return segment;
    } catch (const bip::interprocess_exception& error) {
      if (error.get_error_code() != bip::already_exists_error) {
        return Error{ErrorCode::SYSTEM, "cannot make segment '" + options.name + "': " + error.what()};
      }
    }
    // 2. It exists: is its creator alive?
    auto existing = open_existing(options.name, bip::read_write);
    if (!existing.ok()) {
      if (existing.error().code == ErrorCode::NO_SUCH_CELL) {
        continue;  // removed meanwhile; try again
      }
      if (existing.error().code == ErrorCode::MISMATCH) {  // empty: creator died while making it
        bip::shared_memory_object::remove(options.name.c_str());
        origin = SegmentOrigin::RECREATED;
        note = existing.error().message;
        continue;
      }
      return existing.error();
    }
    auto& mapping = existing.value();
    const int fd = mapping->object.get_mapping_handle().handle;
    const auto* layout = static_cast<SegmentLayout*>(mapping->region.get_address());
    const std::size_t mapped = mapping->region.get_size();
    const std::int32_t recorded_pid =
        mapped >= sizeof(SegmentHeader) ? layout->header.creator_pid.load(std::memory_order_relaxed) : 0;
    if (lock_holder(fd, creator_lock_byte) != 0) {
      return Error{ErrorCode::ALREADY_RUNNING, "cell segment '" + options.name +
                                                   "' is in use by a running supervisor (pid " +
                                                   std::to_string(recorded_pid) + ")"};
    }
    // 3. Stale. Take it over only when asked and when it is ours in every respect; otherwise make it anew.
    const std::string problem = check_header(layout->header, mapped, options.name);
    const bool complete =
        mapped >= sizeof(SegmentHeader) && layout->header.ready.load(std::memory_order_acquire) == 1;
    if (options.resume && problem.empty() && complete) {
      if (!take_lock(fd, creator_lock_byte)) {
        return Error{ErrorCode::ALREADY_RUNNING,
                     "cell segment '" + options.name + "' was taken over by another supervisor just now"};
      }
      auto* writable = static_cast<SegmentLayout*>(mapping->region.get_address());
      SegmentHeader& header = writable->header;
      header.creator_pid.store(getpid(), std::memory_order_relaxed);
      header.supervisor_beat_ns.store(monotonic_ns(), std::memory_order_relaxed);
      const std::uint64_t generation = header.generation.fetch_add(1, std::memory_order_acq_rel) + 1;
      writable->trace.reset();
      writable->engine_doorbell.sleeping.store(0, std::memory_order_relaxed);
      for (std::size_t i = 0; i < max_endpoints; ++i) {
        EndpointChannel& channel = writable->endpoints[i];
        channel.to_engine.reset();
        channel.to_device.reset();
        // A device still alive sees LOST (EndpointHandle::connected() turns false), drops its handle and
        // attaches again, and the monitor resets its rings once more then; a push racing this reset is
        // harmless for that reason. A dead device's endpoint is simply free. The state changes before the
        // generation, and by compare-exchange, so that a device re-attaching meanwhile keeps its request.
        std::uint32_t observed = channel.record.state.load(std::memory_order_acquire);
        if (observed != static_cast<std::uint32_t>(EndpointState::ATTACH_REQUESTED)) {
          const bool alive = lock_holder(fd, endpoint_lock_byte(static_cast<EndpointId>(i))) != 0;
          channel.record.state.compare_exchange_strong(
              observed, static_cast<std::uint32_t>(alive ? EndpointState::LOST : EndpointState::FREE),
              std::memory_order_acq_rel);
        }
        channel.record.generation.fetch_add(1, std::memory_order_acq_rel);
      }
      for (int cell = 0; cell < static_cast<int>(shared_variable_cells); ++cell) {
        writable->variables.clear_holder(cell);  // the engine sets holders again from the resumed marking
      }
      CellSegment segment(std::move(mapping), options.name, true);
      segment.origin_ = SegmentOrigin::RESUMED;
      segment.origin_note_ = "took over segment '" + options.name + "' of dead supervisor pid " +
                             std::to_string(recorded_pid) + " under generation " + std::to_string(generation);
      return segment;
    }
    note =
        "removed stale segment '" + options.name + "' of dead supervisor pid " + std::to_string(recorded_pid);
    if (options.resume) {
      note += problem.empty() ? (complete ? "" : " (it was never completely made, cannot resume)")
                              : " (cannot resume: " + problem + ")";
    }
    existing.value().reset();
    bip::shared_memory_object::remove(options.name.c_str());
    origin = SegmentOrigin::RECREATED;
  }
  return Error{ErrorCode::SYSTEM, "cannot make segment '" + options.name + "': it keeps changing under us"};
}

Result<CellSegment> CellSegment::attach(std::string_view name, SegmentAccess access) {
  prepare_process_for_rings();
  const std::string segment_name_text(name);
  auto existing =
      open_existing(segment_name_text, access == SegmentAccess::READ_ONLY ? bip::read_only : bip::read_write);
  if (!existing.ok()) {
    return existing.error();
  }
  auto& mapping = existing.value();
  const auto* layout = static_cast<const SegmentLayout*>(mapping->region.get_address());
  const std::string problem = check_header(layout->header, mapping->region.get_size(), segment_name_text);
  if (!problem.empty()) {
    return Error{ErrorCode::MISMATCH, problem};
  }
  if (layout->header.ready.load(std::memory_order_acquire) != 1) {
    return Error{ErrorCode::STALE,
                 "segment '" + segment_name_text +
                     "' is not ready (its supervisor is still making it, or died doing so)"};
  }
  if (lock_holder(mapping->object.get_mapping_handle().handle, creator_lock_byte) == 0) {
    return Error{ErrorCode::STALE, "segment '" + segment_name_text + "' is stale: its supervisor (pid " +
                                       std::to_string(layout->header.creator_pid.load()) +
                                       ") is not running"};
  }
  return CellSegment(std::move(mapping), segment_name_text, false);
}

// --- endpoints
// -------------------------------------------------------------------------------------------------

Result<EndpointHandle> EndpointHandle::attach(CellSegment& segment, EndpointId id, std::string_view name,
                                              std::chrono::milliseconds timeout) {
  if (id >= max_endpoints) {
    return Error{ErrorCode::INVALID_ARGUMENT, "endpoint " + std::to_string(id) + " out of range (at most " +
                                                  std::to_string(max_endpoints) + ")"};
  }
  // Our own open file description, so that our lock is ours even when the segment's descriptor is shared.
  const std::string path = "/dev/shm/" + segment.name();
  const int lock_fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (lock_fd < 0) {
    return Error{ErrorCode::SYSTEM, errno_text(("cannot open " + path).c_str(), errno)};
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

// --- monitor
// ---------------------------------------------------------------------------------------------------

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
      const std::uint64_t beat = record.last_heartbeat_ns.load(std::memory_order_relaxed);
      const std::uint64_t limit_ns = static_cast<std::uint64_t>(heartbeat_limit_.count()) * 1000000ULL;
      if (now > beat && now - beat > limit_ns) {
        reason = "no heartbeat for " + std::to_string((now - beat) / 1000000ULL) + " ms (limit " +
                 std::to_string(heartbeat_limit_.count()) + " ms)";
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
