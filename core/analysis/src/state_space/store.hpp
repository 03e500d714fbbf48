// SPDX-License-Identifier: Apache-2.0
#pragma once
// The packed marking store: markings of one fixed size in chunks of an address-space arena, and a tagged
// open-addressing table of 32-bit state numbers over them, on huge pages where the system gives them. The
// lookups are inline here: the explorer calls them once per successor.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "state_space/reserved_buffer.hpp"

namespace cellnet::analysis::state_space {

/// The state-number bits of a table slot whose numbers are `id_bits` wide.
std::uint32_t id_mask_of(std::uint32_t id_bits);
/// A bit-set marking is read and written a word at a time, so buffers of markings stay accessible this many bytes
/// past the last one.
inline constexpr std::size_t MARKING_SLACK = 8;
/// States per chunk of the store (and between two progress reports).
inline constexpr std::uint32_t CHUNK_SHIFT = 16;
inline constexpr std::uint32_t CHUNK_STATES = 1U << CHUNK_SHIFT;

/// The murmur3 finaliser: spreads every input bit over the whole word.
inline std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

/// A hash of `n` bytes, a word at a time (count markings; bit sets hash by Zobrist keys instead).
inline std::uint64_t hash_bytes(const std::uint8_t* p, std::uint32_t n) {
  std::uint64_t h = 0x9E3779B97F4A7C15ULL ^ n;
  std::uint32_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 29;
  }
  if (i < n) {
    std::uint64_t w = 0;
    std::memcpy(&w, p + i, n - i);
    h = (h ^ w) * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 29;
  }
  return mix(h);
}

/// Zeroed memory straight from mmap, on transparent huge pages when large: the table and the markings are
/// touched at random, and with 4 KiB pages nearly every probe would also miss the TLB.
class PageBuffer {
 public:
  PageBuffer() = default;
  /// Maps at least `bytes` (throws std::bad_alloc when the system refuses).
  explicit PageBuffer(std::size_t bytes);
  ~PageBuffer();
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;
  PageBuffer(PageBuffer&& o) noexcept : data_(o.data_), bytes_(o.bytes_) { o.data_ = nullptr; }
  PageBuffer& operator=(PageBuffer&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(bytes_, o.bytes_);
    return *this;
  }
  [[nodiscard]] std::uint8_t* data() const { return data_; }

 private:
  std::uint8_t* data_ = nullptr;
  std::size_t bytes_ = 0;
};

/// Address space for the stored markings, reserved once (inaccessible, so it costs no commit charge even under
/// strict overcommit) and made writable chunk by chunk; pages are backed only as they are written. Chunks taken
/// from it lie end to end, so beyond its first 2 MiB huge pages cover them: a lookup's random read of a stored
/// marking then seldom misses the TLB (10 to 20 % faster on the benchmark models than separately mapped chunks).
class MarkingArena {
 public:
  /// Reserves up to `wanted` bytes (less when the system refuses that much; none at all is possible).
  explicit MarkingArena(std::size_t wanted) : buffer_(wanted) {}

  /// The next `bytes` of the reservation (readable MARKING_SLACK bytes past them), or nullptr when it is used up
  /// or the system refuses to make them writable.
  std::uint8_t* take(std::size_t bytes);

 private:
  ReservedBuffer buffer_;
  std::size_t used_ = 0;
};

}  // namespace cellnet::analysis::state_space

namespace cellnet::analysis {

/// Packed markings in chunks (no reallocation copies, little slack) and a linear-probing table of 32-bit
/// slots: the low `id_bits` bits hold state+1, the others a tag from the hash, so a probe that meets another
/// state's slot rarely has to read that state's marking (the cache miss that dominates exploration). State
/// numbers start 26 bits wide and widen, two bits at a time, as the store fills: the tag shrinks and the
/// table is filed again, so the store holds up to 2^32 - 3 states (memory permitting) with no cap of its own.
class StateSpace::Store {
 public:
  /// The width of state numbers in a new store (64 Mi states; then they widen).
  static constexpr std::uint32_t FIRST_ID_BITS = 26;
  /// States a store can hold at most: 32-bit state numbers, less the empty slot and the UINT32_MAX sentinel.
  static constexpr std::uint64_t MAX_STATES = 0xFFFFFFFFULL - 2;

  /// An empty store of markings `stride` bytes long (at least one), numbering states `id_bits` wide at first
  /// (narrower only to test the widening).
  explicit Store(std::uint32_t stride, std::uint32_t id_bits = FIRST_ID_BITS);
  /// The width of state numbers in the table now.
  [[nodiscard]] std::uint32_t id_bits() const { return id_bits_; }
  /// The slots of the table now.
  [[nodiscard]] std::size_t slots() const { return slots_; }

  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::uint32_t stride() const { return stride_; }
  /// State s's marking; the MARKING_SLACK bytes past it are readable (a bit-set marking is loaded a word at a time).
  [[nodiscard]] const std::uint8_t* at(StateId s) const {
    if (split_ != nullptr) return split_->parts[split_->part[s]]->own_at(split_->local[s]);
    return own_at(s);
  }
  /// About the bytes the store has backed (markings and table).
  [[nodiscard]] std::size_t bytes() const;
  /// The hash a marking is filed under.
  [[nodiscard]] std::uint64_t hash(const std::uint8_t* bytes) const {
    if (zobrist_.empty()) return state_space::hash_bytes(bytes, stride_);
    // Bit-set markings hash as the XOR of one random key per marked place (Zobrist), so that a firing's
    // hash is the parent's XOR a per-transition constant.
    std::uint64_t h = 0;
    if (!byte_keys_.empty()) {
      // The XOR of the keys of every bit pattern of each byte, precomputed: one lookup per byte.
      for (std::uint32_t i = 0; i < stride_; ++i) h ^= byte_keys_[std::size_t{i} * 256 + bytes[i]];
      return h;
    }
    for (std::uint32_t i = 0; i < stride_; ++i) {
      std::uint32_t byte = bytes[i];
      while (byte != 0) {
        const int b = __builtin_ctz(byte);
        byte &= byte - 1;
        h ^= zobrist_[i * 8 + static_cast<std::uint32_t>(b)];
      }
    }
    return h;
  }
  /// Switches to Zobrist hashing with one key per place (bit-set stores only; before the first insert).
  void use_zobrist(std::vector<std::uint64_t> keys);
  /// Hashes as `other` does (before the first insert).
  void hash_like(const Store& other) {
    zobrist_ = other.zobrist_;
    byte_keys_ = other.byte_keys_;
  }
  /// Prefetches the table slot of hash `h`.
  void prefetch(std::uint64_t h) const { __builtin_prefetch(table() + (h & mask_)); }
  /// The table as it is now, for prefetching many slots in a row (valid until the next insert).
  struct Prefetcher {
    const std::uint32_t* table;
    std::size_t mask;
    void operator()(std::uint64_t h) const { __builtin_prefetch(table + (h & mask)); }
  };
  [[nodiscard]] Prefetcher prefetcher() const { return {table(), mask_}; }
  /// Second stage: once the slot is cached, prefetch the marking a matching tag points at.
  void prefetch_marking(std::uint64_t h) const {
    const std::uint32_t v = table()[h & mask_];
    if (v != 0 && (v & ~id_mask_) == tag_of(h)) __builtin_prefetch(own_at((v & id_mask_) - 1));
  }

  /// Finds the marking without changing the store. @note Safe from several threads while nobody inserts.
  [[nodiscard]] StateId find(const std::uint8_t* bytes, std::uint64_t h) const {
    const std::uint32_t tag = tag_of(h);
    const std::uint32_t* slots = table();
    std::size_t slot = h & mask_;
    while (true) {
      const std::uint32_t v = slots[slot];
      if (v == 0) return UINT32_MAX;
      if ((v & ~id_mask_) == tag && equal(own_at((v & id_mask_) - 1), bytes)) return (v & id_mask_) - 1;
      slot = (slot + 1) & mask_;
    }
  }

  /// Finds the marking or, when `may_insert`, adds it. Returns {state, inserted}; state UINT32_MAX when absent.
  std::pair<StateId, bool> find_or_insert(const std::uint8_t* bytes, std::uint64_t h, bool may_insert) {
    const std::uint32_t tag = tag_of(h);
    std::uint32_t* slots = table();
    std::size_t slot = h & mask_;
    while (true) {
      const std::uint32_t v = slots[slot];
      if (v == 0) break;
      if ((v & ~id_mask_) == tag && equal(own_at((v & id_mask_) - 1), bytes)) return {(v & id_mask_) - 1, false};
      slot = (slot + 1) & mask_;
    }
    if (!may_insert || size_ >= MAX_STATES) return {UINT32_MAX, false};
    const auto s = static_cast<StateId>(size_);
    if ((s >> state_space::CHUNK_SHIFT) >= chunks_.size()) add_chunk();
    std::memcpy(const_cast<std::uint8_t*>(own_at(s)), bytes, stride_);
    slots[slot] = tag | (s + 1);
    ++size_;
    if (size_ * 4 > slots_ * 3) {
      refile(slots_ * 2, id_bits_);
    } else if (size_ + 2 > id_mask_) {
      refile(slots_, id_bits_ + 2);  // the next state+1 would not fit: wider numbers, a shorter tag
    }
    return {s, true};
  }

  // The partitioned search (level_search.hpp) files each share of the markings in a store of its own, a part of
  // this one, and numbers them here: state s is then a part's state, and this store keeps no marking itself.

  /// A new part: a store hashing as this one does, owned by this one. @note Not concurrent with anything.
  Store& add_part();
  /// Makes state s of the reserved range the state `local` of part `part`. @note Several threads may place
  /// distinct states at once.
  void place(StateId s, std::size_t part, StateId local) {
    split_->part[s] = static_cast<std::uint8_t>(part);
    split_->local[s] = local;
  }
  /// Room for states [size(), size() + more): their chunks, or their places among the parts. @note Not concurrent
  /// with anything.
  void reserve(std::uint64_t more);
  /// Ends a round of place(): the store now holds `size` states. @note Not concurrent with anything.
  void commit(std::uint64_t size) { size_ = size; }
  /// Forgets every state from `size` on (a search cut back to where it stopped). @note Not concurrent with anything.
  void truncate(std::uint64_t size) {
    size_ = size;
    if (split_ == nullptr) refile(slots_, id_bits_);
  }

  /// Whether two markings of this store's stride are the same.
  [[nodiscard]] bool equal(const std::uint8_t* a, const std::uint8_t* b) const {
    if (stride_ >= 8 && stride_ <= 16) {
      // Two overlapping words cover the marking (up to 128 places): no byte loop on the hot path.
      std::uint64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
      std::memcpy(&x0, a, 8);
      std::memcpy(&y0, b, 8);
      std::memcpy(&x1, a + stride_ - 8, 8);
      std::memcpy(&y1, b + stride_ - 8, 8);
      return ((x0 ^ y0) | (x1 ^ y1)) == 0;
    }
    std::uint32_t i = 0;
    for (; i + 8 <= stride_; i += 8) {
      std::uint64_t x = 0;
      std::uint64_t y = 0;
      std::memcpy(&x, a + i, 8);
      std::memcpy(&y, b + i, 8);
      if (x != y) return false;
    }
    for (; i < stride_; ++i) {
      if (a[i] != b[i]) return false;
    }
    return true;
  }

 private:
  /// State s's marking in this store's own chunks.
  [[nodiscard]] const std::uint8_t* own_at(StateId s) const {
    return chunks_[s >> state_space::CHUNK_SHIFT] + std::size_t{s & (state_space::CHUNK_STATES - 1)} * stride_;
  }
  /// The tag bits of hash `h` where a slot keeps them (above the state number; none once numbers are 32 bits).
  [[nodiscard]] std::uint32_t tag_of(std::uint64_t h) const { return static_cast<std::uint32_t>(h >> 32) & ~id_mask_; }
  /// Room for the next CHUNK_STATES markings: from the arena, or a buffer of its own once that is used up.
  void add_chunk();
  /// Files every state again into a table of `slots` slots with `id_bits`-bit state numbers.
  void refile(std::size_t slots, std::uint32_t id_bits);

  [[nodiscard]] std::uint32_t* table() const { return reinterpret_cast<std::uint32_t*>(table_.data()); }

  std::uint32_t stride_;
  std::vector<std::uint64_t> zobrist_;
  std::vector<std::uint64_t> byte_keys_;  ///< per byte position and value: the XOR of its marked places' keys
  state_space::MarkingArena arena_;
  std::vector<std::uint8_t*> chunks_;  // the arena's, then (when it is used up) the spare ones
  std::vector<state_space::PageBuffer> spare_chunks_;
  state_space::PageBuffer table_;
  std::size_t slots_;
  std::size_t mask_;
  std::uint32_t id_bits_;
  std::uint32_t id_mask_;  ///< the state-number bits of a slot
  std::uint64_t size_ = 0;
  /// The parts that hold the markings, and per state its part and its number there (add_part).
  struct Split {
    std::vector<std::unique_ptr<Store>> parts;
    state_space::ReservedArray<std::uint8_t> part{true};
    state_space::ReservedArray<StateId> local{true};
  };
  std::unique_ptr<Split> split_;
};

}  // namespace cellnet::analysis
