// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Lock-free single-producer single-consumer ring of 64-byte slots, placed in shared memory.
///
/// Counters only increase (64 bits never wrap in practice), so full and empty are never confused and there is
/// no ABA. The producer's counter and its cached copy of the consumer's counter share one cache line, the
/// consumer's another, the sleeper handshake a third. Each slot carries its own sequence number (ring
/// position
/// + 1), so the consumer learns that a message is there from the slot itself: one cache-line transfer. A
/// message larger than one slot spans consecutive slots and is committed by the release store of its first
/// slot's sequence, after every continuation slot is written, so a consumer never sees half a message, even
/// when the producer dies mid-write.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "cellnet/ipc/wait_policy.hpp"

namespace cellnet::ipc {

/// Size of one cache line, the unit of sharing between cores.
inline constexpr std::size_t cache_line_size = 64;

/// Largest payload of one message, in bytes (a command with its program and position file names fits).
inline constexpr std::size_t max_message_payload = 4096;

/// The fixed header every message starts with; the message's sequence number is its slot's sequence.
struct FrameHeader {
  std::uint16_t type = 0;     ///< a MessageType value
  std::uint16_t version = 0;  ///< the version of that type's payload layout
  std::uint32_t size = 0;     ///< payload bytes that follow, at most max_message_payload
};
static_assert(sizeof(FrameHeader) == 8 && std::is_trivially_copyable_v<FrameHeader>);

/// One ring slot: exactly one cache line.
struct alignas(cache_line_size) RingSlot {
  /// Ring position + 1 of the message whose first slot this is, once committed; 0 in continuation slots.
  std::atomic<std::uint64_t> sequence{0};
  /// First slot: FrameHeader then the payload's first bytes; continuation slot: these and payload_tail below.
  std::byte bytes[cache_line_size - sizeof(std::uint64_t)];
};
static_assert(sizeof(RingSlot) == cache_line_size && alignof(RingSlot) == cache_line_size);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "slot sequences are shared between processes");
static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the futex word is shared between processes");

/// Payload bytes in a message's first slot (after the header).
inline constexpr std::size_t first_slot_payload = sizeof(RingSlot::bytes) - sizeof(FrameHeader);
/// Payload bytes in each continuation slot.
inline constexpr std::size_t continuation_slot_payload = sizeof(RingSlot::bytes);

/// Slots a message with this many payload bytes takes.
constexpr std::size_t slots_for_payload(std::size_t payload_bytes) noexcept {
  return payload_bytes <= first_slot_payload
             ? 1
             : 1 + (payload_bytes - first_slot_payload + continuation_slot_payload - 1) /
                       continuation_slot_payload;
}

/// Slots the largest message takes; every ring has at least this many.
inline constexpr std::size_t max_message_slots = slots_for_payload(max_message_payload);

/// What try_push did.
enum class PushStatus {
  OK,         ///< committed; the consumer may read it now
  FULL,       ///< back-pressure: not enough free slots, nothing was written; try again later
  TOO_LARGE,  ///< the payload exceeds max_message_payload; never fits
};

/// What try_pop did.
enum class PopStatus {
  OK,         ///< a message was copied out and its slots released
  EMPTY,      ///< no committed message
  MALFORMED,  ///< the header's size is impossible; the slot was skipped and counted
};

/// A message as the consumer receives it: header, sequence number and payload copied out of the ring.
struct ReceivedFrame {
  FrameHeader header;
  std::uint64_t sequence = 0;  ///< ring position + 1; increases by the slots taken, restarts after a reset
  std::byte payload[max_message_payload];

  /// The payload bytes actually received.
  [[nodiscard]] std::span<const std::byte> bytes() const noexcept { return {payload, header.size}; }
};

/// The ring; lives in shared memory, constructed once by the segment's creator.
/// @tparam Capacity slots, a power of two, at least max_message_slots.
template <std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= max_message_slots, "a ring must hold the largest message");
  static_assert((Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");

 public:
  /// Number of slots.
  static constexpr std::size_t capacity = Capacity;

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Writes one message of the given type and payload, or reports back-pressure.
  /// @note Producer only (one thread of one process); lock-free, no system call unless the consumer sleeps;
  ///       real-time safe.
  PushStatus try_push(std::uint16_t type, std::uint16_t version,
                      std::span<const std::byte> payload) noexcept {
    if (payload.size() > max_message_payload) {
      return PushStatus::TOO_LARGE;
    }
    const std::size_t slots = slots_for_payload(payload.size());
    const std::uint64_t write = producer_.write_index.load(std::memory_order_relaxed);
    if (write + slots - producer_.cached_read_index > Capacity) {
      producer_.cached_read_index = consumer_.read_index.load(std::memory_order_acquire);
      if (write + slots - producer_.cached_read_index > Capacity) {
        return PushStatus::FULL;
      }
    }
    // Continuation slots first, so that the first slot's release store commits all of them at once.
    std::size_t done = std::min(payload.size(), first_slot_payload);
    for (std::size_t i = 1; i < slots; ++i) {
      RingSlot& slot = slots_[(write + i) & (Capacity - 1)];
      slot.sequence.store(0, std::memory_order_relaxed);
      const std::size_t chunk = std::min(payload.size() - done, continuation_slot_payload);
      std::memcpy(slot.bytes, payload.data() + done, chunk);
      done += chunk;
    }
    RingSlot& first = slots_[write & (Capacity - 1)];
    const FrameHeader header{type, version, static_cast<std::uint32_t>(payload.size())};
    std::memcpy(first.bytes, &header, sizeof header);
    if (!payload.empty()) {
      std::memcpy(first.bytes + sizeof header, payload.data(), std::min(payload.size(), first_slot_payload));
    }
    first.sequence.store(write + 1, std::memory_order_release);
    producer_.write_index.store(write + slots, std::memory_order_relaxed);
    wake_consumer_if_sleeping();
    return PushStatus::OK;
  }

  /// Copies the oldest committed message out and releases its slots.
  /// @note Consumer only (one thread of one process); lock-free, never blocks; real-time safe.
  PopStatus try_pop(ReceivedFrame& out) noexcept {
    const std::uint64_t read = consumer_.read_index.load(std::memory_order_relaxed);
    const RingSlot& first = slots_[read & (Capacity - 1)];
    if (first.sequence.load(std::memory_order_acquire) != read + 1) {
      return PopStatus::EMPTY;
    }
    std::memcpy(&out.header, first.bytes, sizeof out.header);
    if (out.header.size > max_message_payload) {
      // Only a corrupt producer writes this; we cannot know its length, so skip one slot and count it.
      consumer_.malformed.fetch_add(1, std::memory_order_relaxed);
      consumer_.read_index.store(read + 1, std::memory_order_release);
      return PopStatus::MALFORMED;
    }
    out.sequence = read + 1;
    const std::size_t size = out.header.size;
    const std::size_t slots = slots_for_payload(size);
    std::size_t done = std::min(size, first_slot_payload);
    std::memcpy(out.payload, first.bytes + sizeof(FrameHeader), done);
    for (std::size_t i = 1; i < slots; ++i) {
      const RingSlot& slot = slots_[(read + i) & (Capacity - 1)];
      const std::size_t chunk = std::min(size - done, continuation_slot_payload);
      std::memcpy(out.payload + done, slot.bytes, chunk);
      done += chunk;
    }
    consumer_.read_index.store(read + slots, std::memory_order_release);
    return PopStatus::OK;
  }

  /// True when a committed message is waiting.
  /// @note Consumer only; lock-free.
  [[nodiscard]] bool has_message() const noexcept {
    const std::uint64_t read = consumer_.read_index.load(std::memory_order_relaxed);
    return slots_[read & (Capacity - 1)].sequence.load(std::memory_order_acquire) == read + 1;
  }

  /// Waits until a message is there or the deadline passes; spins per the policy, then sleeps on a futex.
  /// @note Consumer only; blocks (that is its purpose); returns true when a message is waiting.
  bool wait_for_message(const WaitPolicy& policy, std::chrono::steady_clock::time_point deadline) noexcept {
    for (std::uint32_t i = 0; i < policy.spin_iterations || policy.busy_poll; ++i) {
      if (has_message()) {
        return true;
      }
      cpu_relax();
      if (policy.busy_poll && (i & 1023) == 1023 && std::chrono::steady_clock::now() >= deadline) {
        return false;
      }
    }
    for (;;) {
      const std::uint32_t ticket = wait_.futex_word.load(std::memory_order_acquire);
      wait_.consumer_sleeping.store(1, std::memory_order_relaxed);
      heavy_fence();  // pairs with the producer's light_fence: either it sees the flag or we see its message
      if (has_message()) {
        wait_.consumer_sleeping.store(0, std::memory_order_relaxed);
        return true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        wait_.consumer_sleeping.store(0, std::memory_order_relaxed);
        return false;
      }
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
      futex_wait(&wait_.futex_word, ticket, std::min(left + std::chrono::microseconds(1), policy.max_sleep));
      wait_.consumer_sleeping.store(0, std::memory_order_relaxed);
      if (has_message()) {
        return true;
      }
    }
  }

  /// Empties the ring and zeroes every slot; the next message has sequence 1 again. The malformed and refused
  /// counts are kept: they say what went wrong since the ring was made, across attachments.
  /// @note Only while neither side uses the ring (the engine does it under a new generation, peer detached).
  void reset() noexcept {
    for (RingSlot& slot : slots_) {
      slot.sequence.store(0, std::memory_order_relaxed);
    }
    producer_.write_index.store(0, std::memory_order_relaxed);
    producer_.cached_read_index = 0;
    consumer_.read_index.store(0, std::memory_order_relaxed);
    wait_.consumer_sleeping.store(0, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_seq_cst);
  }

  /// Slots written so far (producer's counter).
  /// @note Any thread or process; a relaxed snapshot.
  [[nodiscard]] std::uint64_t written_slots() const noexcept {
    return producer_.write_index.load(std::memory_order_relaxed);
  }
  /// Malformed frames the consumer skipped (a header whose size is impossible).
  /// @note Any thread or process, read-only mappings too; a relaxed snapshot.
  [[nodiscard]] std::uint64_t malformed_count() const noexcept {
    return consumer_.malformed.load(std::memory_order_relaxed);
  }
  /// Frames the consumer popped and refused (they decode to no valid message: another build's type or version,
  /// a size or field out of range). Counted here, in shared memory, so that any process can read it.
  /// @note Any thread or process, read-only mappings too; a relaxed snapshot.
  [[nodiscard]] std::uint64_t refused_count() const noexcept {
    return consumer_.refused.load(std::memory_order_relaxed);
  }
  /// Counts one frame the consumer refused (receive() does it).
  /// @note Consumer only; lock-free; real-time safe.
  void count_refused() noexcept { consumer_.refused.fetch_add(1, std::memory_order_relaxed); }

 private:
  void wake_consumer_if_sleeping() noexcept {
    light_fence();
    if (wait_.consumer_sleeping.load(std::memory_order_relaxed) != 0) {
      wait_.futex_word.fetch_add(1, std::memory_order_release);
      futex_wake(&wait_.futex_word, 1);
    }
  }

  struct alignas(cache_line_size) ProducerLine {
    std::atomic<std::uint64_t> write_index{0};
    std::uint64_t cached_read_index = 0;
  };
  struct alignas(cache_line_size) ConsumerLine {
    std::atomic<std::uint64_t> read_index{0};
    std::atomic<std::uint64_t> malformed{0};
    std::atomic<std::uint64_t> refused{0};
  };
  struct alignas(cache_line_size) WaitLine {
    std::atomic<std::uint32_t> consumer_sleeping{0};
    std::atomic<std::uint32_t> futex_word{0};
  };

  ProducerLine producer_;
  ConsumerLine consumer_;
  WaitLine wait_;
  RingSlot slots_[Capacity];
};

// The other process maps the same bytes: three control lines, then the slots, nothing else.
static_assert(sizeof(SpscRing<256>) == 3 * cache_line_size + 256 * sizeof(RingSlot));
static_assert(alignof(SpscRing<256>) == cache_line_size);
static_assert(std::is_standard_layout_v<SpscRing<256>>);

}  // namespace cellnet::ipc
