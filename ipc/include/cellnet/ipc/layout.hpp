// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The cell segment's fixed layout: what lies where in the shared memory every process of a cell maps,
/// and the hash of every size and offset that two builds must agree on.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "cellnet/ipc/doorbell.hpp"
#include "cellnet/ipc/message.hpp"
#include "cellnet/ipc/shared_variable.hpp"
#include "cellnet/ipc/spsc_ring.hpp"
#include "cellnet/ipc/trace_ring.hpp"

namespace cellnet::ipc {

/// Endpoints (devices or controllers) one segment serves.
inline constexpr std::size_t max_endpoints = 16;
/// Slots of each endpoint ring (engine -> device and device -> engine).
inline constexpr std::size_t endpoint_ring_capacity = 256;
/// Events the trace ring has room for (4 MiB of slots): the most a cell's `trace.ring_events` may ask.
inline constexpr std::size_t max_trace_ring_events = 65536;
/// Events the trace ring keeps when the cell does not say.
inline constexpr std::size_t default_trace_ring_events = 4096;
/// Shared variable cells.
inline constexpr std::size_t shared_variable_cells = 32;
/// "CELLNET1" little-endian: the first eight bytes of every segment.
inline constexpr std::uint64_t segment_magic = 0x3154454E4C4C4543ULL;
/// Bumped by hand when the layout changes meaning without changing size (the hash catches the rest).
/// 3: the endpoint record counts what its device dropped, the rings what their consumer refused; message
/// layout 4. 4: the trace ring's capacity is the creator's choice, recorded in the ring.
inline constexpr std::uint32_t segment_layout_version = 4;

/// An endpoint's ring, either direction.
using EndpointRing = SpscRing<endpoint_ring_capacity>;
/// The cell's trace ring.
using CellTraceRing = TraceRing<max_trace_ring_events>;
/// A reader of the cell's trace ring.
using CellTraceReader = TraceReader<max_trace_ring_events>;
/// The cell's shared variables.
using CellVariables = SharedVariableTable<shared_variable_cells>;

/// Where an endpoint is in its attach protocol (endpoint.hpp).
enum class EndpointState : std::uint32_t {
  FREE = 0,              ///< nobody; the engine does not send
  ATTACH_REQUESTED = 1,  ///< a device asked to attach; the engine resets its rings and answers ATTACHED
  ATTACHED = 2,          ///< both sides use the rings under the record's generation
  LOST = 3,              ///< the device died or stopped beating; waits for it to come back
};

/// What went wrong without stopping anything on one endpoint, both directions summed: a snapshot for
/// `cellnet status` and the log.
struct EndpointCounters {
  std::uint64_t signals_dropped = 0;  ///< signals the device emitted under a name the wire cannot carry
  std::uint64_t samples_dropped = 0;  ///< samples whose name or value count the wire cannot carry
  std::uint64_t malformed_frames =
      0;  ///< frames a consumer skipped because their header's size was impossible
  std::uint64_t refused_messages =
      0;  ///< frames that decoded to no valid message (type, version, size, field)

  /// Adds another endpoint's counts (a cell's sum).
  EndpointCounters& operator+=(const EndpointCounters& other) noexcept {
    signals_dropped += other.signals_dropped;
    samples_dropped += other.samples_dropped;
    malformed_frames += other.malformed_frames;
    refused_messages += other.refused_messages;
    return *this;
  }
  /// Equal counts (what a warning compares against).
  friend bool operator==(const EndpointCounters&, const EndpointCounters&) = default;
};

/// Per-endpoint bookkeeping shared by engine and device.
struct alignas(cache_line_size) EndpointRecord {
  std::atomic<std::uint32_t> state{0};
  std::atomic<std::int32_t> pid{0};
  std::atomic<std::uint64_t> generation{0};         ///< bumped by each ring reset
  std::atomic<std::uint64_t> last_heartbeat_ns{0};  ///< monotonic_ns() of the device's last beat
  char name[32] = {};
  /// Written by the device's host only, read by anyone; they outlive attachments (counted since the segment
  /// was made), so a device process that re-attaches does not hide what it dropped before.
  std::atomic<std::uint64_t> signals_dropped{0};
  std::atomic<std::uint64_t> samples_dropped{0};
};
static_assert(sizeof(EndpointRecord) == 2 * cache_line_size);

/// One endpoint: its record and its two rings.
struct EndpointChannel {
  EndpointRecord record;
  EndpointRing to_engine;  ///< device produces, engine consumes
  EndpointRing to_device;  ///< engine produces, device consumes

  /// What this endpoint's device dropped and its two consumers refused.
  /// @note Any thread of any process, read-only mappings too; a relaxed snapshot.
  [[nodiscard]] EndpointCounters counters() const noexcept {
    return {record.signals_dropped.load(std::memory_order_relaxed),
            record.samples_dropped.load(std::memory_order_relaxed),
            to_engine.malformed_count() + to_device.malformed_count(),
            to_engine.refused_count() + to_device.refused_count()};
  }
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
  for (const std::uint64_t value : {std::uint64_t{sizeof(SegmentLayout)},
                                    std::uint64_t{sizeof(SegmentHeader)},
                                    std::uint64_t{offsetof(SegmentLayout, endpoints)},
                                    std::uint64_t{offsetof(SegmentLayout, trace)},
                                    std::uint64_t{offsetof(SegmentLayout, variables)},
                                    std::uint64_t{offsetof(SegmentLayout, engine_doorbell)},
                                    std::uint64_t{sizeof(EndpointChannel)},
                                    std::uint64_t{sizeof(EndpointRecord)},
                                    std::uint64_t{offsetof(EndpointChannel, to_engine)},
                                    std::uint64_t{offsetof(EndpointChannel, to_device)},
                                    std::uint64_t{sizeof(RingSlot)},
                                    std::uint64_t{sizeof(FrameHeader)},
                                    std::uint64_t{sizeof(TraceEvent)},
                                    std::uint64_t{sizeof(SharedVariableCell)},
                                    std::uint64_t{max_endpoints},
                                    std::uint64_t{endpoint_ring_capacity},
                                    std::uint64_t{max_trace_ring_events},
                                    std::uint64_t{shared_variable_cells},
                                    std::uint64_t{max_message_payload},
                                    std::uint64_t{message_layout_version},
                                    std::uint64_t{max_variable_size}}) {
    hash = detail::fnv1a(hash, value);
  }
  return hash;
}

/// This build's layout hash.
inline constexpr std::uint64_t layout_hash = compute_layout_hash();

}  // namespace cellnet::ipc
