// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The trace ring: one writer that never waits, any number of read-only readers that count what they
/// lost.
///
/// Overwrite-oldest. The ring has room for MaxCapacity slots and uses the first capacity() of them, a power
/// of two its creator chose (a cell's `trace.ring_events`). Event n lives in slot n mod capacity(), guarded
/// by that slot's seqlock word: 2n+1 while the writer writes it, 2n+2 once written. A reader that expects
/// event n and finds a larger word knows the writer lapped it; it jumps to the oldest event still in the ring
/// and adds the events it skipped to its lost count, so events read + events lost = events written, exactly.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "cellnet/ipc/spsc_ring.hpp"

namespace cellnet::ipc {

/// One trace event: 56 bytes, what the engine saw or did.
struct TraceEvent {
  std::uint64_t time_ns = 0;  ///< monotonic_ns() when it happened
  std::uint32_t kind = 0;     ///< what happened (firing, gate change, command, ...), defined by the engine
  std::uint32_t subject = 0;  ///< which transition, place, gate or endpoint
  std::uint64_t values[5] = {};
};
static_assert(sizeof(TraceEvent) == 56 && std::is_trivially_copyable_v<TraceEvent>);

/// One trace slot: a seqlock word and the event as relaxed atomic words (no data race, no torn word).
struct alignas(cache_line_size) TraceSlot {
  std::atomic<std::uint64_t> sequence{0};
  std::atomic<std::uint64_t> words[sizeof(TraceEvent) / sizeof(std::uint64_t)];
};
static_assert(sizeof(TraceSlot) == cache_line_size);

/// True for a capacity a trace ring may use: a power of two from 1 to `max`.
constexpr bool valid_trace_capacity(std::uint64_t capacity, std::uint64_t max) noexcept {
  return capacity > 0 && capacity <= max && (capacity & (capacity - 1)) == 0;
}

/// The ring; lives in shared memory, constructed by the segment's creator.
template <std::size_t MaxCapacity>
class TraceRing {
  static_assert(valid_trace_capacity(MaxCapacity, MaxCapacity), "capacity must be a power of two");

 public:
  /// Slots it has room for.
  static constexpr std::size_t max_capacity = MaxCapacity;

  /// A ring using all its slots.
  TraceRing() noexcept {
    for (TraceSlot& slot : slots_) {
      for (auto& word : slot.words) {
        word.store(0, std::memory_order_relaxed);
      }
    }
  }
  TraceRing(const TraceRing&) = delete;
  TraceRing& operator=(const TraceRing&) = delete;

  /// Appends one event, overwriting the oldest when full.
  /// @note The one writer thread only; wait-free, never blocks on readers; real-time safe.
  void write(const TraceEvent& event) noexcept {
    const std::uint64_t n = head_.load(std::memory_order_relaxed);
    TraceSlot& slot = slots_[n & (capacity_ - 1)];
    std::uint64_t words[sizeof(TraceEvent) / sizeof(std::uint64_t)];
    std::memcpy(words, &event, sizeof words);
    slot.sequence.store(2 * n + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < std::size(words); ++i) {
      slot.words[i].store(words[i], std::memory_order_relaxed);
    }
    slot.sequence.store(2 * n + 2, std::memory_order_release);
    head_.store(n + 1, std::memory_order_release);
  }

  /// Events written so far.
  /// @note Any thread of any process, including read-only mappings.
  [[nodiscard]] std::uint64_t written() const noexcept { return head_.load(std::memory_order_acquire); }

  /// Slots in use: the events a reader can still find.
  /// @note Any thread of any process; fixed between resets.
  [[nodiscard]] std::uint64_t capacity() const noexcept { return capacity_; }

  /// Empties the ring (a new generation) and uses `capacity` slots from now on (valid_trace_capacity()).
  /// @note Only while no reader is attached and the writer is stopped.
  void reset(std::uint64_t capacity = MaxCapacity) noexcept {
    for (TraceSlot& slot : slots_) {
      slot.sequence.store(0, std::memory_order_relaxed);
    }
    capacity_ = valid_trace_capacity(capacity, MaxCapacity) ? capacity : MaxCapacity;
    head_.store(0, std::memory_order_release);
  }

 private:
  template <std::size_t>
  friend class TraceReader;

  alignas(cache_line_size) std::atomic<std::uint64_t> head_{0};
  std::uint64_t capacity_ = MaxCapacity;  ///< written before a reader attaches, then only read
  TraceSlot slots_[MaxCapacity];
};

/// What TraceReader::try_read did.
enum class TraceReadStatus {
  OK,     ///< an event was read
  EMPTY,  ///< nothing new yet
};

/// A reader's cursor over a (possibly read-only mapped) trace ring; each reader has its own.
template <std::size_t MaxCapacity>
class TraceReader {
 public:
  /// Where a new reader starts.
  enum class Start {
    OLDEST_ALIVE,  ///< the oldest event still in the ring; nothing counts as lost
    BEGINNING,     ///< event 0; events already overwritten count as lost
    NOW,           ///< the next event written
  };

  /// Attaches to a ring.
  /// @note Any thread of any process; read-only access to the ring.
  explicit TraceReader(const TraceRing<MaxCapacity>& ring, Start start = Start::OLDEST_ALIVE) noexcept
      : ring_(&ring), capacity_(ring.capacity()) {
    const std::uint64_t head = ring.written();
    switch (start) {
      case Start::OLDEST_ALIVE:
        next_ = head > capacity_ ? head - capacity_ : 0;
        break;
      case Start::BEGINNING:
        next_ = 0;
        break;
      case Start::NOW:
        next_ = head;
        break;
    }
  }

  /// Attaches to a ring at event number `position` (e.g. one a snapshot was taken at); events before it
  /// are neither read nor counted as lost.
  /// @note Any thread of any process; read-only access to the ring.
  TraceReader(const TraceRing<MaxCapacity>& ring, std::uint64_t position) noexcept
      : ring_(&ring), capacity_(ring.capacity()), next_(position) {}

  /// Reads the next event, first skipping (and counting) any the writer has overwritten.
  /// @note The thread owning this reader; lock-free, never disturbs the writer.
  TraceReadStatus try_read(TraceEvent& out) noexcept {
    for (;;) {
      const TraceSlot& slot = ring_->slots_[next_ & (capacity_ - 1)];
      const std::uint64_t expected = 2 * next_ + 2;
      const std::uint64_t before = slot.sequence.load(std::memory_order_acquire);
      if (before == expected) {
        std::uint64_t words[sizeof(TraceEvent) / sizeof(std::uint64_t)];
        for (std::size_t i = 0; i < std::size(words); ++i) {
          words[i] = slot.words[i].load(std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_acquire);
        const std::uint64_t after = slot.sequence.load(std::memory_order_relaxed);
        if (after == expected) {
          std::memcpy(&out, words, sizeof out);
          ++next_;
          ++read_;
          return TraceReadStatus::OK;
        }
      } else if (before < expected) {
        return TraceReadStatus::EMPTY;  // not written yet (or being written right now)
      }
      // The writer has lapped us: everything before the oldest event still in the ring is lost.
      const std::uint64_t head = ring_->written();
      const std::uint64_t oldest = head > capacity_ ? head - capacity_ : 0;
      if (oldest > next_) {
        lost_ += oldest - next_;
        next_ = oldest;
      } else {
        // head not yet visible beyond the slot we saw overwritten; the slot's word tells us the event it
        // holds.
        const std::uint64_t newest_in_slot =
            (std::max(before, slot.sequence.load(std::memory_order_acquire)) - 1) / 2;
        const std::uint64_t skip_to = newest_in_slot + 1 > capacity_ ? newest_in_slot + 1 - capacity_ : 0;
        if (skip_to > next_) {
          lost_ += skip_to - next_;
          next_ = skip_to;
        } else {
          lost_ += 1;  // our event n was overwritten by n + k*Capacity; it alone is gone for certain
          next_ += 1;
        }
      }
    }
  }

  /// Events this reader lost because the writer overwrote them first.
  [[nodiscard]] std::uint64_t lost() const noexcept { return lost_; }
  /// Events this reader has read.
  [[nodiscard]] std::uint64_t read() const noexcept { return read_; }
  /// The number of the next event it will read.
  [[nodiscard]] std::uint64_t next() const noexcept { return next_; }

 private:
  const TraceRing<MaxCapacity>* ring_;
  std::uint64_t capacity_;  ///< the ring's, read once: fixed while anyone reads
  std::uint64_t next_ = 0;
  std::uint64_t read_ = 0;
  std::uint64_t lost_ = 0;
};

static_assert(sizeof(TraceRing<1024>) == cache_line_size + 1024 * sizeof(TraceSlot));

}  // namespace cellnet::ipc
