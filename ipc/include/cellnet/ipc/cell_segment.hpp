// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The cell's shared-memory segment: a fixed layout (layout.hpp) made once by the supervisor, checked
/// by everyone who attaches, recreated or taken over when its creator died.
///
/// Liveness of the creator and of each endpoint is an open-file-description lock on one byte of the segment
/// file (byte 0: the creator, byte 1 + i: endpoint i; endpoint.hpp): the kernel drops it when the process
/// dies, whatever the pid is reused for, and testing it with F_OFD_GETLK does not take it.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cellnet/ipc/layout.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// How a supervisor makes its segment.
struct SegmentOptions {
  std::string name;  ///< from segment_name()
  std::string cell;  ///< recorded in the header, for messages
  unsigned mode =
      0600;  ///< file mode of the segment (and the control socket); a config may open it to a group
  bool resume = false;  ///< take over a stale segment (after the checks) instead of recreating it
  /// Events the trace ring keeps: a power of two up to max_trace_ring_events (another value keeps the most).
  std::uint64_t trace_events = default_trace_ring_events;
  /// With resume: the variables' holders stay as they are (a split cell's shared segment, whose other
  /// controllers' devices go on holding what their firings gave them), instead of being cleared.
  bool keep_holders = false;
  /// Fills a segment made anew (not one taken over) before it is marked ready, so no process that attaches
  /// sees it half set up: the variables' table of a split cell, whose parts attach the moment it is ready.
  /// Runs on the creating thread.
  std::function<void(SegmentLayout&)> before_ready = nullptr;
};

/// What create() found.
enum class SegmentOrigin {
  CREATED,    ///< there was no segment
  RECREATED,  ///< a stale segment (creator dead) was removed and made anew
  RESUMED,    ///< a stale segment was taken over: rings reset under a new generation, variables kept
};

/// How an attacher maps the segment.
enum class SegmentAccess { READ_WRITE, READ_ONLY };

/// A mapped cell segment; the creator (supervisor) owns it, others attach.
class CellSegment {
 public:
  /// Makes the segment for a supervisor. Refuses when a live supervisor owns it; a stale one is recreated, or
  /// taken over with options.resume.
  static Result<CellSegment> create(const SegmentOptions& options);
  /// Maps an existing segment; checks magic, layout version and hash and that its creator lives, and refuses
  /// with a message naming what differs.
  static Result<CellSegment> attach(std::string_view name, SegmentAccess access = SegmentAccess::READ_WRITE);
  /// Removes the segment name (mappings stay valid until unmapped); true when it existed.
  static bool remove(std::string_view name) noexcept;

  CellSegment(CellSegment&&) noexcept;
  CellSegment& operator=(CellSegment&&) noexcept;
  ~CellSegment();

  /// The shared layout.
  /// @note Only for READ_WRITE mappings; a READ_ONLY mapping faults on any write.
  [[nodiscard]] SegmentLayout& layout() noexcept { return *layout_; }
  /// The shared layout, read-only.
  [[nodiscard]] const SegmentLayout& layout() const noexcept { return *layout_; }
  /// The segment's name.
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// How create() came by the segment (CREATED for attach()).
  [[nodiscard]] SegmentOrigin origin() const noexcept { return origin_; }
  /// Why the segment was recreated or resumed, for the log; empty when CREATED.
  [[nodiscard]] const std::string& origin_note() const noexcept { return origin_note_; }
  /// The segment file's descriptor (for the liveness locks).
  [[nodiscard]] int fd() const noexcept;
  /// True when this object removes the name on destruction (the creator's does).
  [[nodiscard]] bool owns_name() const noexcept { return owns_name_; }
  /// Keeps the name when destroyed (a supervisor that wants the segment to survive it, tests of staleness).
  void release_name() noexcept { owns_name_ = false; }

  /// The mapping (opaque: Boost.Interprocess stays out of this header).
  struct Mapping;

 private:
  CellSegment(std::unique_ptr<Mapping> mapping, std::string name, bool owns_name);
  /// create()'s first phase: makes the segment exclusively; nullopt when one exists already.
  static std::optional<Result<CellSegment>> make_fresh(const SegmentOptions& options, SegmentOrigin origin,
                                                       const std::string& note);
  /// create()'s second phase, for a segment that exists: refuses a live owner, takes a stale one over (with
  /// options.resume, when it is ours in every respect), or removes it and returns nullopt, saying why in
  /// origin and note, so that the next make_fresh() makes it anew.
  static std::optional<Result<CellSegment>> take_over_stale(const SegmentOptions& options,
                                                            SegmentOrigin& origin, std::string& note);

  std::unique_ptr<Mapping> mapping_;
  SegmentLayout* layout_ = nullptr;
  std::string name_;
  bool owns_name_ = false;
  SegmentOrigin origin_ = SegmentOrigin::CREATED;
  std::string origin_note_;
};

}  // namespace cellnet::ipc
