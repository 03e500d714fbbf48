// SPDX-License-Identifier: Apache-2.0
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
#include <utility>

#include "cellnet/ipc/endpoint.hpp"
#include "errno_text.hpp"

namespace cellnet::ipc {
namespace bip = boost::interprocess;

struct CellSegment::Mapping {
  bip::shared_memory_object object;
  bip::mapped_region region;
};

namespace {

std::string hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
  return text;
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
  // A stale segment removed by take_over_stale() is made anew by the next make_fresh(); another supervisor
  // racing us for the name can make that fail again, hence a few attempts.
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (auto fresh = make_fresh(options, origin, note)) return std::move(*fresh);
    if (auto existing = take_over_stale(options, origin, note)) return std::move(*existing);
  }
  return Error{ErrorCode::SYSTEM, "cannot make segment '" + options.name + "': it keeps changing under us"};
}

std::optional<Result<CellSegment>> CellSegment::make_fresh(const SegmentOptions& options,
                                                           SegmentOrigin origin, const std::string& note) {
  try {
    auto mapping = std::make_unique<Mapping>();
    mapping->object = bip::shared_memory_object(bip::create_only, options.name.c_str(), bip::read_write,
                                                bip::permissions(static_cast<int>(options.mode)));
    const int fd = mapping->object.get_mapping_handle().handle;
    if (!take_lock(fd, creator_lock_byte)) {
      return Error{ErrorCode::SYSTEM,
                   detail::errno_text("segment '" + options.name + "': liveness lock", errno)};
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
    layout->trace.reset(options.trace_events);
    options.cell.copy(header.cell_name, std::min(options.cell.size(), sizeof header.cell_name - 1));
    for (EndpointChannel& channel : layout->endpoints) {
      channel.record.generation.store(1, std::memory_order_relaxed);
    }
    if (options.before_ready) options.before_ready(*layout);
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
  return std::nullopt;
}

namespace {

/// Takes a stale segment over for a resumed supervisor: rings reset under a new generation, variables kept;
/// returns that generation.
std::uint64_t take_over(SegmentLayout& layout, int fd, std::uint64_t trace_events, bool keep_holders) noexcept {
  SegmentHeader& header = layout.header;
  header.creator_pid.store(getpid(), std::memory_order_relaxed);
  header.supervisor_beat_ns.store(monotonic_ns(), std::memory_order_relaxed);
  const std::uint64_t generation = header.generation.fetch_add(1, std::memory_order_acq_rel) + 1;
  layout.trace.reset(trace_events);
  layout.engine_doorbell.sleeping.store(0, std::memory_order_relaxed);
  for (std::size_t i = 0; i < max_endpoints; ++i) {
    EndpointChannel& channel = layout.endpoints[i];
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
  for (int cell = 0; !keep_holders && cell < static_cast<int>(shared_variable_cells); ++cell) {
    layout.variables.clear_holder(cell);  // the engine sets holders again from the resumed marking
  }
  return generation;
}

}  // namespace

std::optional<Result<CellSegment>> CellSegment::take_over_stale(const SegmentOptions& options,
                                                                SegmentOrigin& origin, std::string& note) {
  auto existing = open_existing(options.name, bip::read_write);
  if (!existing.ok()) {
    if (existing.error().code == ErrorCode::NO_SUCH_CELL) {
      return std::nullopt;  // removed meanwhile; try again
    }
    if (existing.error().code == ErrorCode::MISMATCH) {  // empty: creator died while making it
      bip::shared_memory_object::remove(options.name.c_str());
      origin = SegmentOrigin::RECREATED;
      note = existing.error().message;
      return std::nullopt;
    }
    return Result<CellSegment>(existing.error());
  }
  auto& mapping = existing.value();
  const int fd = mapping->object.get_mapping_handle().handle;
  auto* layout = static_cast<SegmentLayout*>(mapping->region.get_address());
  const std::size_t mapped = mapping->region.get_size();
  const std::int32_t recorded_pid =
      mapped >= sizeof(SegmentHeader) ? layout->header.creator_pid.load(std::memory_order_relaxed) : 0;
  if (lock_holder(fd, creator_lock_byte) != 0) {
    return Error{ErrorCode::ALREADY_RUNNING, "cell segment '" + options.name +
                                                 "' is in use by a running supervisor (pid " +
                                                 std::to_string(recorded_pid) + ")"};
  }
  // Stale. Take it over only when asked and when it is ours in every respect; otherwise make it anew.
  const std::string problem = check_header(layout->header, mapped, options.name);
  const bool complete =
      mapped >= sizeof(SegmentHeader) && layout->header.ready.load(std::memory_order_acquire) == 1;
  if (options.resume && problem.empty() && complete) {
    if (!take_lock(fd, creator_lock_byte)) {
      return Error{ErrorCode::ALREADY_RUNNING,
                   "cell segment '" + options.name + "' was taken over by another supervisor just now"};
    }
    const std::uint64_t generation = take_over(*layout, fd, options.trace_events, options.keep_holders);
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
  return std::nullopt;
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

}  // namespace cellnet::ipc
