// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Shared variables under mutex places (paper section 4.3, Fig. 18): named cells, seqlock snapshots,
/// and writes only by the endpoint that holds the mutex place's token.

#include <atomic>
#include <cstddef>
#include <cstring>
#include <cstdint>
#include <span>
#include <string_view>

#include "cellnet/ipc/pid_lock.hpp"
#include "cellnet/ipc/spsc_ring.hpp"

namespace cellnet::ipc {

/// Who writes or reads: an endpoint identity the supervisor assigns (the engine is ENGINE_ENDPOINT).
using EndpointId = std::uint32_t;
/// The engine's own identity.
inline constexpr EndpointId engine_endpoint = 0xFFFF'FFFEU;
/// No holder.
inline constexpr EndpointId no_endpoint = 0xFFFF'FFFFU;

/// Largest value of one shared variable, in bytes (a pose of doubles fits several times).
inline constexpr std::size_t max_variable_size = 128;
/// Longest variable name, not counting the terminating NUL.
inline constexpr std::size_t max_variable_name = 47;

/// What a write did.
enum class VariableWriteStatus {
  OK,
  NOT_HOLDER,  ///< the writer does not hold the mutex place's token: refused and counted
  BUSY,        ///< another write of the same cell is in progress (a protocol error): refused and counted
  WRONG_SIZE,  ///< the value's size is not the cell's size
};

/// One named cell in shared memory: a line of metadata (set up once, holder changed by the engine), then the
/// seqlock word, the value and the refusal counter on lines of their own, so that writes of the value do not
/// disturb readers of the metadata.
struct alignas(cache_line_size) SharedVariableCell {
  char name[max_variable_name + 1] = {};
  std::uint32_t mutex_place = 0;  ///< the place whose token guards it (an index the engine defines)
  std::uint32_t size = 0;         ///< bytes of the value
  std::atomic<std::uint32_t> defined{0};
  std::atomic<EndpointId> holder{no_endpoint};
  alignas(cache_line_size) std::atomic<std::uint64_t> sequence{0};  ///< seqlock: odd while written
  std::atomic<std::uint64_t> words[max_variable_size / sizeof(std::uint64_t)];
  std::atomic<std::uint64_t> refused_writes{0};
  /// How many times the value was handed over with its mutex between controllers of a split cell: its version
  /// across machines, so a value that comes late over the network never replaces a newer one.
  std::atomic<std::uint64_t> handovers{0};
};
static_assert(std::atomic<EndpointId>::is_always_lock_free);
static_assert(offsetof(SharedVariableCell, sequence) == cache_line_size, "the metadata fills exactly one line");
static_assert(sizeof(SharedVariableCell) == 4 * cache_line_size);

/// A fixed table of shared variables, allocated with the segment.
template <std::size_t Cells>
class SharedVariableTable {
 public:
  /// Number of cells.
  static constexpr std::size_t capacity = Cells;

  /// Defines a cell; returns its index, or -1 when the table is full, the name too long or taken, or the size
  /// too large.
  /// @note Any process at once (a PidLock); blocks for as long as another process defines.
  int define(std::string_view name, std::uint32_t mutex_place, std::size_t size) noexcept {
    const PidLock lock(define_lock_);
    return find(name) >= 0 ? -1 : define_unlocked(name, mutex_place, size);
  }
  /// The cell named `name`: the one defined already, else one defined now as define() does; -1 when define()
  /// refuses. Parts of a split cell that start (or reload) at once define the same names in one table: each
  /// name gets one cell.
  /// @note Any process at once (a PidLock).
  int find_or_define(std::string_view name, std::uint32_t mutex_place, std::size_t size) noexcept {
    const PidLock lock(define_lock_);
    const int found = find(name);
    return found >= 0 ? found : define_unlocked(name, mutex_place, size);
  }

  /// How many cells are defined.
  /// @note Any thread or process.
  [[nodiscard]] std::size_t defined_count() const noexcept {
    std::size_t count = 0;
    for (std::size_t i = 0; i < Cells; ++i) count += cells_[i].defined.load(std::memory_order_acquire) != 0 ? 1 : 0;
    return count;
  }

  /// The index of a cell by name, or -1.
  /// @note Any thread or process.
  [[nodiscard]] int find(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < Cells; ++i) {
      if (cells_[i].defined.load(std::memory_order_acquire) != 0 &&
          name == std::string_view(cells_[i].name)) {
        return static_cast<int>(i);
      }
    }
    return -1;
  }

  /// Records who holds the cell's mutex place (the P transition fired for that endpoint).
  /// @note The engine thread only.
  void set_holder(int cell, EndpointId endpoint) noexcept {
    cells_[cell].holder.store(endpoint, std::memory_order_release);
  }
  /// Clears the holder (the V transition fired).
  /// @note The engine thread only.
  void clear_holder(int cell) noexcept { cells_[cell].holder.store(no_endpoint, std::memory_order_release); }
  /// Who holds the cell now.
  /// @note Any thread or process.
  [[nodiscard]] EndpointId holder(int cell) const noexcept {
    return cells_[cell].holder.load(std::memory_order_acquire);
  }

  /// Writes the cell's value if writer holds its mutex place; otherwise refuses and counts.
  /// @note Any thread of any process; lock-free, never blocks; real-time safe.
  VariableWriteStatus write(int cell_index, EndpointId writer, std::span<const std::byte> value) noexcept {
    SharedVariableCell& cell = cells_[cell_index];
    if (value.size() != cell.size) {
      cell.refused_writes.fetch_add(1, std::memory_order_relaxed);
      return VariableWriteStatus::WRONG_SIZE;
    }
    if (cell.holder.load(std::memory_order_acquire) != writer) {
      cell.refused_writes.fetch_add(1, std::memory_order_relaxed);
      return VariableWriteStatus::NOT_HOLDER;
    }
    return write_value(cell, value) ? VariableWriteStatus::OK : VariableWriteStatus::BUSY;
  }

  /// Stores a value another controller's table had at hand-over number `handovers` (a split cell's controller
  /// on another machine released it), whoever holds it here; false, and nothing stored, when this table's value
  /// is that hand-over's or a later one's.
  /// @note The engine thread only; lock-free, never blocks.
  bool store(int cell_index, std::uint64_t handovers, std::span<const std::byte> value) noexcept {
    SharedVariableCell& cell = cells_[cell_index];
    if (value.size() != cell.size || handovers <= cell.handovers.load(std::memory_order_acquire)) return false;
    if (!write_value(cell, value)) return false;  // a holder here writes: this table's value is newer
    cell.handovers.store(handovers, std::memory_order_release);
    return true;
  }
  /// The cell's hand-over number (SharedVariableCell::handovers).
  /// @note Any thread or process.
  [[nodiscard]] std::uint64_t handovers(int cell) const noexcept {
    return cells_[cell].handovers.load(std::memory_order_acquire);
  }
  /// Counts one more hand-over (this controller released the mutex) and returns its number.
  /// @note The engine thread only.
  std::uint64_t count_handover(int cell) noexcept {
    return cells_[cell].handovers.fetch_add(1, std::memory_order_acq_rel) + 1;
  }

  /// Copies a consistent snapshot of the value into out (the cell's size); returns its version (writes so
  /// far), retrying while a write is in progress.
  /// @note Any thread of any process, including read-only mappings; lock-free, never blocks the writer.
  std::uint64_t read(int cell_index, std::span<std::byte> out) const noexcept {
    const SharedVariableCell& cell = cells_[cell_index];
    const std::size_t count = (cell.size + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
    std::uint64_t words[max_variable_size / sizeof(std::uint64_t)];
    for (;;) {
      const std::uint64_t before = cell.sequence.load(std::memory_order_acquire);
      if ((before & 1U) != 0) {
        cpu_relax();
        continue;
      }
      for (std::size_t i = 0; i < count; ++i) {
        words[i] = cell.words[i].load(std::memory_order_relaxed);
      }
      std::atomic_thread_fence(std::memory_order_acquire);
      if (cell.sequence.load(std::memory_order_relaxed) == before) {
        std::memcpy(out.data(), words, std::min<std::size_t>(out.size(), cell.size));
        return before / 2;
      }
    }
  }

  /// Writes refused so far for one cell.
  /// @note Any thread or process.
  [[nodiscard]] std::uint64_t refused_writes(int cell) const noexcept {
    return cells_[cell].refused_writes.load(std::memory_order_relaxed);
  }
  /// The cell's name.
  [[nodiscard]] std::string_view name(int cell) const noexcept { return cells_[cell].name; }
  /// The cell's value size.
  [[nodiscard]] std::size_t size(int cell) const noexcept { return cells_[cell].size; }
  /// The cell's mutex place.
  [[nodiscard]] std::uint32_t mutex_place(int cell) const noexcept { return cells_[cell].mutex_place; }

 private:
  /// Writes the value under the cell's seqlock; false when another write holds it.
  static bool write_value(SharedVariableCell& cell, std::span<const std::byte> value) noexcept {
    // Claiming the seqlock with a CAS keeps it consistent even if a buggy second writer slipped past the
    // check.
    std::uint64_t sequence = cell.sequence.load(std::memory_order_relaxed);
    if ((sequence & 1U) != 0 ||
        !cell.sequence.compare_exchange_strong(sequence, sequence + 1, std::memory_order_relaxed)) {
      cell.refused_writes.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    std::atomic_thread_fence(std::memory_order_release);
    std::uint64_t words[max_variable_size / sizeof(std::uint64_t)] = {};
    std::memcpy(words, value.data(), value.size());
    const std::size_t count = (value.size() + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
    for (std::size_t i = 0; i < count; ++i) {
      cell.words[i].store(words[i], std::memory_order_relaxed);
    }
    cell.sequence.store(sequence + 2, std::memory_order_release);
    return true;
  }

  /// define() with the lock held.
  int define_unlocked(std::string_view name, std::uint32_t mutex_place, std::size_t size) noexcept {
    if (name.empty() || name.size() > max_variable_name || size == 0 || size > max_variable_size) return -1;
    for (std::size_t i = 0; i < Cells; ++i) {
      SharedVariableCell& cell = cells_[i];
      if (cell.defined.load(std::memory_order_relaxed) == 0) {
        name.copy(cell.name, name.size());
        cell.name[name.size()] = '\0';
        cell.mutex_place = mutex_place;
        cell.size = static_cast<std::uint32_t>(size);
        cell.holder.store(no_endpoint, std::memory_order_relaxed);
        cell.sequence.store(0, std::memory_order_relaxed);
        for (auto& word : cell.words) {
          word.store(0, std::memory_order_relaxed);
        }
        cell.defined.store(1, std::memory_order_release);  // find() reads the name only after this
        return static_cast<int>(i);
      }
    }
    return -1;
  }

  alignas(cache_line_size) PidLockWord define_lock_{0};
  SharedVariableCell cells_[Cells];
};

}  // namespace cellnet::ipc
