#pragma once
/// @file The cell's shared-memory segment: a fixed layout made once by the supervisor, checked by everyone
/// who attaches, recreated or taken over when its creator died.
///
/// Naming: the segment of cell C is `cellnet.C`, of controller K of a split cell `cellnet.C.K`
/// (segment_name()); it lives in /dev/shm, and the control socket lies beside it (control_socket_path()).
/// Liveness of the creator and of each endpoint is an open-file-description lock on one byte of the segment
/// file (byte 0: the creator, byte 1 + i: endpoint i): the kernel drops it when the process dies, whatever
/// the pid is reused for, and testing it with F_OFD_GETLK does not take it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/doorbell.hpp"
#include "cellnet/ipc/message.hpp"
#include "cellnet/ipc/result.hpp"
#include "cellnet/ipc/shared_variable.hpp"
#include "cellnet/ipc/spsc_ring.hpp"
#include "cellnet/ipc/trace_ring.hpp"

namespace cellnet::ipc {

/// Endpoints (devices or controllers) one segment serves.
inline constexpr std::size_t max_endpoints = 16;
/// Slots of each endpoint ring (engine -> device and device -> engine).
inline constexpr std::size_t endpoint_ring_capacity = 256;
/// Events the trace ring keeps.
inline constexpr std::size_t trace_ring_capacity = 4096;
/// Shared variable cells.
inline constexpr std::size_t shared_variable_cells = 32;
/// "CELLNET1" little-endian: the first eight bytes of every segment.
inline constexpr std::uint64_t segment_magic = 0x3154454E4C4C4543ULL;
/// Bumped by hand when the layout changes meaning without changing size (the hash catches the rest).
inline constexpr std::uint32_t segment_layout_version = 2;

/// An endpoint's ring, either direction.
using EndpointRing = SpscRing<endpoint_ring_capacity>;
/// The cell's trace ring.
using CellTraceRing = TraceRing<trace_ring_capacity>;
/// A reader of the cell's trace ring.
using CellTraceReader = TraceReader<trace_ring_capacity>;
/// The cell's shared variables.
using CellVariables = SharedVariableTable<shared_variable_cells>;

/// Where an endpoint is in its attach protocol.
enum class EndpointState : std::uint32_t {
  FREE = 0,              ///< nobody; the engine does not send
  ATTACH_REQUESTED = 1,  ///< a device asked to attach; the engine resets its rings and answers ATTACHED
  ATTACHED = 2,          ///< both sides use the rings under the record's generation
  LOST = 3,              ///< the device died or stopped beating; waits for it to come back
};

/// Per-endpoint bookkeeping shared by engine and device.
struct alignas(cache_line_size) EndpointRecord {
  std::atomic<std::uint32_t> state{0};
  std::atomic<std::int32_t> pid{0};
  std::atomic<std::uint64_t> generation{0};         ///< bumped by each ring reset
  std::atomic<std::uint64_t> last_heartbeat_ns{0};  ///< monotonic_ns() of the device's last beat
  char name[32] = {};
};

/// One endpoint: its record and its two rings.
struct EndpointChannel {
  EndpointRecord record;
  EndpointRing to_engine;  ///< device produces, engine consumes
  EndpointRing to_device;  ///< engine produces, device consumes
};

/// The segment's first bytes; magic, version and hash keep their offsets in every future layout.
struct alignas(cache_line_size) SegmentHeader {
  std::uint64_t magic = 0;
  std::uint32_t layout_version = 0;
  std::uint32_t reserved = 0;
  std::uint64_t layout_hash = 0;
  std::uint64_t total_size = 0;
  std::atomic<std::uint32_t> ready{0};  ///< 1 once the creator finished initialising
  std::atomic<std::int32_t> creator_pid{0};
  std::atomic<std::uint64_t> generation{0};  ///< bumped when a supervisor takes the segment over
  char cell_name[64] = {};
  /// monotonic_ns() of the supervisor's last beat: a device whose supervisor is silent beyond the cell's
  /// heartbeat limit stops its motion (a hung supervisor holds its liveness lock, so the lock cannot tell).
  std::atomic<std::uint64_t> supervisor_beat_ns{0};
};
static_assert(offsetof(SegmentHeader, magic) == 0 && offsetof(SegmentHeader, layout_version) == 8 &&
                  offsetof(SegmentHeader, layout_hash) == 16 && offsetof(SegmentHeader, total_size) == 24,
              "the fields an attacher checks first never move");

/// Everything in the segment; allocated whole at creation, nothing allocated later.
struct SegmentLayout {
  SegmentHeader header;
  EndpointChannel endpoints[max_endpoints];
  CellTraceRing trace;
  CellVariables variables;
  /// Rung by every producer into the engine (each device after a push to to_engine, an attach request, the
  /// control thread): the engine sleeps on it instead of polling its rings.
  Doorbell engine_doorbell;
};
static_assert(std::is_standard_layout_v<SegmentLayout>);
static_assert(offsetof(SegmentLayout, endpoints) % cache_line_size == 0);
static_assert(offsetof(SegmentLayout, trace) % cache_line_size == 0);
static_assert(offsetof(SegmentLayout, variables) % cache_line_size == 0);
static_assert(offsetof(SegmentLayout, engine_doorbell) % cache_line_size == 0);
static_assert(sizeof(EndpointChannel) % cache_line_size == 0);

namespace detail {
constexpr std::uint64_t fnv1a(std::uint64_t hash, std::uint64_t value) noexcept {
  for (int i = 0; i < 8; ++i) {
    hash ^= (value >> (8 * i)) & 0xFFU;
    hash *= 0x100000001B3ULL;
  }
  return hash;
}
}  // namespace detail

/// A hash of every size and offset the other process relies on; two builds with different layouts differ
/// here.
constexpr std::uint64_t compute_layout_hash() noexcept {
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  for (const std::uint64_t value :
       {std::uint64_t{sizeof(SegmentLayout)}, std::uint64_t{sizeof(SegmentHeader)},
        std::uint64_t{offsetof(SegmentLayout, endpoints)}, std::uint64_t{offsetof(SegmentLayout, trace)},
        std::uint64_t{offsetof(SegmentLayout, variables)}, std::uint64_t{offsetof(SegmentLayout, engine_doorbell)},
        std::uint64_t{sizeof(EndpointChannel)},
        std::uint64_t{offsetof(EndpointChannel, to_engine)},
        std::uint64_t{offsetof(EndpointChannel, to_device)}, std::uint64_t{sizeof(RingSlot)},
        std::uint64_t{sizeof(FrameHeader)}, std::uint64_t{sizeof(TraceEvent)},
        std::uint64_t{sizeof(SharedVariableCell)}, std::uint64_t{max_endpoints},
        std::uint64_t{endpoint_ring_capacity}, std::uint64_t{trace_ring_capacity},
        std::uint64_t{shared_variable_cells}, std::uint64_t{max_message_payload},
        std::uint64_t{message_layout_version}, std::uint64_t{max_variable_size}}) {
    hash = detail::fnv1a(hash, value);
  }
  return hash;
}

/// This build's layout hash.
inline constexpr std::uint64_t layout_hash = compute_layout_hash();

/// The segment name of a cell (and of one controller of a split cell, also written `CELL.CONTROLLER` as
/// `cell`); empty when a name has characters outside [A-Za-z0-9_-] or is empty.
std::string segment_name(std::string_view cell, std::string_view controller = {});

/// The control socket path beside a segment: /dev/shm/<segment>.sock.
std::string control_socket_path(std::string_view segment);

/// The shared memory object of a cell's simulated world (plugins/sim), `cellnet-world.<cell>`: a prefix of
/// its own, so that no controller name can collide with it. The supervisor removes it on a fresh start.
std::string world_object_name(std::string_view cell);

/// How a supervisor makes its segment.
struct SegmentOptions {
  std::string name;  ///< from segment_name()
  std::string cell;  ///< recorded in the header, for messages
  unsigned mode =
      0600;  ///< file mode of the segment (and the control socket); a config may open it to a group
  bool resume = false;  ///< take over a stale segment (after the checks) instead of recreating it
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

  std::unique_ptr<Mapping> mapping_;
  SegmentLayout* layout_ = nullptr;
  std::string name_;
  bool owns_name_ = false;
  SegmentOrigin origin_ = SegmentOrigin::CREATED;
  std::string origin_note_;
};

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
  std::string reason;     ///< for LOST: "process 123 exited" or "no heartbeat for 250 ms (limit 100 ms)"
};

/// The engine side of peer liveness: answers attach requests, detects dead and hung peers.
class PeerMonitor {
 public:
  /// Watches every endpoint of the segment; heartbeat_limit 0 disables the heartbeat check.
  explicit PeerMonitor(CellSegment& segment,
                       std::chrono::milliseconds heartbeat_limit = std::chrono::milliseconds(100)) noexcept
      : segment_(&segment), heartbeat_limit_(heartbeat_limit) {}

  /// Checks every endpoint once; returns what changed. Drain a LOST endpoint's to_engine ring before the next
  /// poll: a device that comes back gets both rings reset.
  /// @note The engine thread only (it is the rings' reset authority); a system call per attached endpoint.
  std::vector<PeerEvent> poll();

  /// True when the endpoint is ATTACHED (the engine may send to it).
  [[nodiscard]] bool attached(EndpointId id) const noexcept;

 private:
  CellSegment* segment_;
  std::chrono::milliseconds heartbeat_limit_;
  bool was_lost_[max_endpoints] = {};
  bool was_attached_[max_endpoints] = {};
};

}  // namespace cellnet::ipc
