// Breadth-first exploration over packed markings. The store is the queue: states are numbered in the order
// they are found and expanded in that order, so the numbering is the BFS order and parents give shortest paths.
//
// Speed comes from four things: (1) enabledness is tested only for the transitions "watched" by a marked
// place (each transition is watched by one of its input or read places, so an unmarked sentinel rules it out
// without looking at the others), (2) transitions with the same inputs and outputs make one successor, looked up
// once, with an arc for each enabled member, (3) markings are fixed-size words on the stack, never heap vectors,
// and (4) a flat open-addressing table of 32-bit state numbers over packed markings on huge pages, whose lookups
// are prefetched one state ahead.
#include "cellnet/analysis/state_space.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <cstring>
#include <map>
#include <new>
#include <span>
#include <thread>
#include <tuple>
#include <type_traits>
#include <unordered_set>

namespace cellnet::analysis {

namespace {

inline std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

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

}  // namespace

namespace detail {

constexpr std::size_t HUGE_PAGE = 2U * 1024U * 1024U;
/// A bit-set marking is read and written a word at a time, so buffers of markings stay accessible this many bytes
/// past the last one.
constexpr std::size_t MARKING_SLACK = 8;

/// `bytes` rounded up to what the kernel backs them with: whole 4 KiB pages up to one huge page, whole huge pages
/// beyond (where the memory is advised to be on them).
inline std::size_t backed_bytes(std::size_t bytes) {
  const std::size_t unit = bytes > HUGE_PAGE ? HUGE_PAGE : 4096;
  return (bytes + unit - 1) / unit * unit;
}

/// Zeroed memory straight from mmap, on transparent huge pages when large: the table and the markings are
/// touched at random, and with 4 KiB pages nearly every probe would also miss the TLB.
class PageBuffer {
 public:
  PageBuffer() = default;
  explicit PageBuffer(std::size_t bytes) : bytes_(backed_bytes(bytes)) {
    void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc{};
    if (bytes_ >= HUGE_PAGE) madvise(p, bytes_, MADV_HUGEPAGE);
    data_ = static_cast<std::uint8_t*>(p);
  }
  ~PageBuffer() {
    if (data_ != nullptr) munmap(data_, bytes_);
  }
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
  explicit MarkingArena(std::size_t wanted) {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page = sysconf(_SC_PAGESIZE);
    if (page > 0) page_ = static_cast<std::size_t>(page);
    if (pages > 0 && page > 0) {
      wanted = std::min(wanted, static_cast<std::size_t>(pages) * static_cast<std::size_t>(page));
    }
    for (std::size_t bytes = round_up(wanted); bytes >= MIN_RESERVE; bytes /= 2) {
      void* p = mmap(nullptr, bytes + HUGE_PAGE, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (p == MAP_FAILED) continue;
      mapping_ = static_cast<std::uint8_t*>(p);
      mapped_ = bytes + HUGE_PAGE;
      base_ = mapping_ + (HUGE_PAGE - reinterpret_cast<std::uintptr_t>(mapping_) % HUGE_PAGE) % HUGE_PAGE;
      capacity_ = bytes;
      // Not the first huge page: a small net's few states stay on 4 KiB pages.
      madvise(base_ + HUGE_PAGE, capacity_ - HUGE_PAGE, MADV_HUGEPAGE);
      return;
    }
  }
  ~MarkingArena() {
    if (mapping_ != nullptr) munmap(mapping_, mapped_);
  }
  MarkingArena(const MarkingArena&) = delete;
  MarkingArena& operator=(const MarkingArena&) = delete;

  /// The next `bytes` of the reservation (readable 8 bytes past them), or nullptr when it is used up or the
  /// system refuses to make them writable.
  std::uint8_t* take(std::size_t bytes) {
    if (mapping_ == nullptr || capacity_ - used_ < bytes + MARKING_SLACK) return nullptr;
    // Past the first huge page, whole huge pages: a fault fills one only when all of it is writable.
    const std::size_t unit = used_ + bytes + MARKING_SLACK > HUGE_PAGE ? HUGE_PAGE : page_;
    const std::size_t end = std::min(capacity_, (used_ + bytes + MARKING_SLACK + unit - 1) / unit * unit);
    if (end > writable_) {
      if (mprotect(base_ + writable_, end - writable_, PROT_READ | PROT_WRITE) != 0) return nullptr;
      writable_ = end;
    }
    std::uint8_t* p = base_ + used_;
    used_ += bytes;
    return p;
  }

 private:
  static constexpr std::size_t MIN_RESERVE = 64U * HUGE_PAGE;
  static std::size_t round_up(std::size_t bytes) {
    return std::max(MIN_RESERVE, (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE);
  }
  std::uint8_t* mapping_ = nullptr;
  std::size_t mapped_ = 0;
  std::uint8_t* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t writable_ = 0;
  std::size_t page_ = 4096;  // mprotect's unit
};

}  // namespace detail

namespace {

using detail::MARKING_SLACK;
using detail::MarkingArena;
using detail::PageBuffer;

constexpr std::uint32_t CHUNK_SHIFT = 16;
constexpr std::uint32_t CHUNK_STATES = 1U << CHUNK_SHIFT;

}  // namespace

/// Packed markings in chunks (no reallocation copies, little slack) and a linear-probing table of 32-bit
/// slots: the low 26 bits hold state+1, the high 6 bits a tag from the hash, so a probe that meets another
/// state's slot rarely has to read that state's marking (the cache miss that dominates exploration).
class StateSpace::Store {
 public:
  static constexpr std::uint32_t ID_BITS = 26;
  static constexpr std::uint32_t ID_MASK = (1U << ID_BITS) - 1;
  /// States a store can hold (the tag shares the slot with the state number).
  static constexpr std::uint64_t MAX_STATES = ID_MASK - 1;

  explicit Store(std::uint32_t stride)
      : stride_(stride == 0 ? 1 : stride),
        arena_(std::size_t{MAX_STATES} * stride_),
        table_(1024 * sizeof(std::uint32_t)),
        slots_(1024),
        mask_(1023) {}

  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::uint32_t stride() const { return stride_; }
  /// State s's marking; the 8 bytes past it are readable (a bit-set marking is loaded a word at a time).
  [[nodiscard]] const std::uint8_t* at(StateId s) const {
    return chunks_[s >> CHUNK_SHIFT] + std::size_t{s & (CHUNK_STATES - 1)} * stride_;
  }
  [[nodiscard]] std::size_t bytes() const {
    const std::size_t chunk = std::size_t{CHUNK_STATES} * stride_;
    const std::size_t in_arena = chunks_.size() - spare_chunks_.size();
    const std::size_t written = std::min<std::size_t>(size_ * stride_, in_arena * chunk);
    // About what is backed: at most 2 MiB too many when the system gives no huge pages.
    return detail::backed_bytes(written) + spare_chunks_.size() * chunk + slots_ * sizeof(std::uint32_t);
  }
  [[nodiscard]] std::uint64_t hash(const std::uint8_t* bytes) const {
    if (zobrist_.empty()) return hash_bytes(bytes, stride_);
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
  void use_zobrist(std::vector<std::uint64_t> keys) {
    zobrist_ = std::move(keys);
    // Per byte position, the hash of each of its 256 values (2 KiB per byte: only for up to 512 places).
    if (stride_ > 64) return;
    byte_keys_.assign(std::size_t{stride_} * 256, 0);
    for (std::uint32_t i = 0; i < stride_; ++i) {
      for (std::uint32_t v = 1; v < 256; ++v) {
        const std::uint32_t low = v & (v - 1);  // v without its lowest bit: already computed
        byte_keys_[i * 256 + v] = byte_keys_[i * 256 + low] ^ zobrist_[i * 8 + static_cast<std::uint32_t>(__builtin_ctz(v))];
      }
    }
  }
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
    if (v != 0 && (v >> ID_BITS) == static_cast<std::uint32_t>(h >> 58)) __builtin_prefetch(at((v & ID_MASK) - 1));
  }

  /// Finds the marking without changing the store. @note Safe from several threads while nobody inserts.
  [[nodiscard]] StateId find(const std::uint8_t* bytes, std::uint64_t h) const {
    const std::uint32_t tag = static_cast<std::uint32_t>(h >> 58) << ID_BITS;
    const std::uint32_t* slots = table();
    std::size_t slot = h & mask_;
    while (true) {
      const std::uint32_t v = slots[slot];
      if (v == 0) return UINT32_MAX;
      if ((v & ~ID_MASK) == tag && equal(at((v & ID_MASK) - 1), bytes)) return (v & ID_MASK) - 1;
      slot = (slot + 1) & mask_;
    }
  }

  /// Finds the marking or, when `may_insert`, adds it. Returns {state, inserted}; state UINT32_MAX when absent.
  std::pair<StateId, bool> find_or_insert(const std::uint8_t* bytes, std::uint64_t h, bool may_insert) {
    const std::uint32_t tag = static_cast<std::uint32_t>(h >> 58) << ID_BITS;
    std::uint32_t* slots = table();
    std::size_t slot = h & mask_;
    while (true) {
      const std::uint32_t v = slots[slot];
      if (v == 0) break;
      if ((v & ~ID_MASK) == tag && equal(at((v & ID_MASK) - 1), bytes)) return {(v & ID_MASK) - 1, false};
      slot = (slot + 1) & mask_;
    }
    if (!may_insert || size_ >= MAX_STATES) return {UINT32_MAX, false};
    const auto s = static_cast<StateId>(size_);
    if ((s >> CHUNK_SHIFT) >= chunks_.size()) {
      std::uint8_t* chunk = arena_.take(std::size_t{CHUNK_STATES} * stride_);
      if (chunk == nullptr) chunk = spare_chunks_.emplace_back(std::size_t{CHUNK_STATES} * stride_ + MARKING_SLACK).data();
      chunks_.push_back(chunk);
    }
    std::memcpy(const_cast<std::uint8_t*>(at(s)), bytes, stride_);
    slots[slot] = tag | (s + 1);
    ++size_;
    if (size_ * 4 > slots_ * 3) grow();
    return {s, true};
  }

 private:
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

  void grow() {
    const std::size_t slots = slots_ * 2;
    PageBuffer bigger_buffer(slots * sizeof(std::uint32_t));
    auto* bigger = reinterpret_cast<std::uint32_t*>(bigger_buffer.data());
    const std::size_t mask = slots - 1;
    // Each state's slot is prefetched AHEAD states before it is placed: the random writes into the new table
    // then overlap instead of waiting one after the other.
    constexpr std::uint64_t AHEAD = 64;
    std::uint64_t hashes[AHEAD];
    auto hash_of = [&](std::uint64_t s) {
      const std::uint64_t h = hash(at(static_cast<StateId>(s)));
      __builtin_prefetch(&bigger[h & mask], 1);
      hashes[s % AHEAD] = h;
    };
    for (std::uint64_t s = 0; s < std::min(AHEAD, size_); ++s) hash_of(s);
    for (std::uint64_t s = 0; s < size_; ++s) {
      const std::uint64_t h = hashes[s % AHEAD];
      if (s + AHEAD < size_) hash_of(s + AHEAD);
      std::size_t slot = h & mask;
      while (bigger[slot] != 0) slot = (slot + 1) & mask;
      bigger[slot] = (static_cast<std::uint32_t>(h >> 58) << ID_BITS) | static_cast<std::uint32_t>(s + 1);
    }
    table_ = std::move(bigger_buffer);
    slots_ = slots;
    mask_ = mask;
  }

  [[nodiscard]] std::uint32_t* table() const { return reinterpret_cast<std::uint32_t*>(table_.data()); }

  std::uint32_t stride_;
  std::vector<std::uint64_t> zobrist_;
  std::vector<std::uint64_t> byte_keys_;  ///< per byte position and value: the XOR of its marked places' keys
  MarkingArena arena_;
  std::vector<std::uint8_t*> chunks_;      // the arena's, then (when it is used up) the spare ones
  std::vector<PageBuffer> spare_chunks_;
  PageBuffer table_;
  std::size_t slots_;
  std::size_t mask_;
  std::uint64_t size_ = 0;
};

StateSpace::StateSpace() = default;
StateSpace::~StateSpace() = default;
StateSpace::StateSpace(StateSpace&&) noexcept = default;
StateSpace& StateSpace::operator=(StateSpace&&) noexcept = default;

std::uint64_t StateSpace::state_count() const { return store_ ? store_->size() : 0; }
std::size_t StateSpace::store_bytes() const { return store_ ? store_->bytes() : 0; }

void StateSpace::marking(StateId state, std::vector<std::uint32_t>& out) const {
  out.assign(places_, 0);
  const std::uint8_t* bytes = store_->at(state);
  if (bit_store_) {
    for (std::uint32_t p = 0; p < places_; ++p) out[p] = (bytes[p / 8] >> (p % 8)) & 1U;
  } else {
    std::memcpy(out.data(), bytes, std::size_t{places_} * sizeof(std::uint32_t));
  }
}

std::vector<net::TransitionId> StateSpace::witness(StateId state) const {
  std::vector<net::TransitionId> out;
  if (parent_.empty()) return out;
  while (state != 0) {
    out.push_back(parent_transition_[state]);
    state = parent_[state];
  }
  std::reverse(out.begin(), out.end());
  return out;
}

namespace {

/// Which transitions a state tests, and which of them make the same successor. Transitions with the same inputs
/// and outputs (a guard unfolded into one transition per value it reads, like Dekker's `withdraw_i_j` for every
/// j) reach the same marking from any marking: a group of them makes one successor, looked up once, with an arc
/// for each of its enabled members.
struct Watch {
  std::vector<std::uint32_t> begin;   // per place, into list
  std::vector<std::uint32_t> list;    // groups watched by the place
  std::vector<std::uint32_t> always;  // groups with no input, read or place gate to watch
  std::vector<std::uint32_t> member_begin;  // per group, into members (plus one end)
  std::vector<net::TransitionId> members;        // a group's transitions in id order (see each_enabled for theirs)
};

std::vector<bool> blocked_by_gates(const net::CompiledNet& net, const std::map<std::string, bool>& fixed) {
  std::vector<bool> blocked(net.transition_count(), false);
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& g : net.permissive[t]) {
      if (g.kind == net::GateKind::PLACE) continue;
      auto it = fixed.find(net.signals[g.index].name);
      if (it != fixed.end() && !it->second) blocked[t] = true;
      for (const auto& h : net.inhibitive[t]) {
        if (h.kind == g.kind && h.index == g.index) blocked[t] = true;  // must be true and false at once
      }
    }
    for (const auto& g : net.inhibitive[t]) {
      if (g.kind == net::GateKind::PLACE) continue;
      auto it = fixed.find(net.signals[g.index].name);
      if (it != fixed.end() && it->second) blocked[t] = true;
    }
  }
  return blocked;
}

Watch make_watch(const net::CompiledNet& net, const std::vector<bool>& blocked) {
  const std::size_t np = net.place_count();
  constexpr std::uint32_t NO_SENTINEL = UINT32_MAX;
  // The best sentinel is a place that is seldom marked. Shared variables and resources usually start marked
  // and stay marked most of the time, local control states do not: prefer an initially empty place. Only places
  // `usable` says every member of the group needs are candidates, so that one sentinel serves the whole group.
  auto sentinel_of = [&](net::TransitionId t, const auto& usable) {
    std::int64_t sentinel = -1;
    for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) {
        if (!usable(a.place)) continue;
        if (sentinel < 0 || (net.initial[a.place] == 0 && net.initial[static_cast<std::size_t>(sentinel)] != 0)) {
          sentinel = a.place;
        }
      }
    }
    if (sentinel < 0) {
      for (const auto& g : net.permissive[t]) {
        if (g.kind == net::GateKind::PLACE && usable(g.index)) {
          sentinel = g.index;
          break;
        }
      }
    }
    return sentinel < 0 ? NO_SENTINEL : static_cast<std::uint32_t>(sentinel);
  };
  // Transitions by effect (inputs and outputs), in the order of their first member.
  using Arcs = std::vector<std::pair<net::PlaceId, std::uint32_t>>;
  auto arcs_of = [](const std::vector<net::WeightedPlace>& arcs) {
    Arcs out;
    for (const auto& a : arcs) out.emplace_back(a.place, a.weight);
    std::sort(out.begin(), out.end());
    return out;
  };
  std::map<std::pair<Arcs, Arcs>, std::uint32_t> effect_of;
  std::vector<std::vector<net::TransitionId>> effects;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (blocked[t]) continue;
    auto [it, fresh] = effect_of.try_emplace({arcs_of(net.inputs[t]), arcs_of(net.outputs[t])},
                                             static_cast<std::uint32_t>(effects.size()));
    if (fresh) effects.emplace_back();
    effects[it->second].push_back(t);
  }
  // One group per effect, watched on a place all its members need; an effect without one (members without a
  // common input, say) makes a group per sentinel of its members.
  std::vector<std::vector<net::TransitionId>> groups;
  std::vector<std::uint32_t> watched;
  std::vector<std::uint32_t> needed_by(np, 0);  // members of the effect at hand that need the place
  std::vector<std::int64_t> counted(np, -1);    // the last member counted for the place
  for (const auto& members : effects) {
    std::vector<net::PlaceId> touched;
    for (const net::TransitionId t : members) {
      auto need = [&](net::PlaceId p) {
        if (counted[p] == static_cast<std::int64_t>(t)) return;
        counted[p] = t;
        if (needed_by[p]++ == 0) touched.push_back(p);
      };
      for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
        for (const auto& a : *arcs) need(a.place);
      }
      for (const auto& g : net.permissive[t]) {
        if (g.kind == net::GateKind::PLACE) need(g.index);
      }
    }
    const std::uint32_t shared =
        sentinel_of(members.front(), [&](net::PlaceId p) { return needed_by[p] == members.size(); });
    if (shared != NO_SENTINEL || members.size() == 1) {
      groups.push_back(members);
      watched.push_back(shared);
    } else {
      std::map<std::uint32_t, std::size_t> group_on;
      for (const net::TransitionId t : members) {
        const std::uint32_t own = sentinel_of(t, [](net::PlaceId) { return true; });
        auto [it, fresh] = group_on.try_emplace(own, groups.size());
        if (fresh) {
          groups.emplace_back();
          watched.push_back(own);
        }
        groups[it->second].push_back(t);
      }
    }
    for (const net::PlaceId p : touched) needed_by[p] = 0;
  }
  Watch w;
  std::vector<std::vector<std::uint32_t>> per(np);
  for (std::uint32_t g = 0; g < groups.size(); ++g) {
    w.member_begin.push_back(static_cast<std::uint32_t>(w.members.size()));
    w.members.insert(w.members.end(), groups[g].begin(), groups[g].end());
    if (watched[g] == NO_SENTINEL) {
      w.always.push_back(g);
    } else {
      per[watched[g]].push_back(g);
    }
  }
  w.member_begin.push_back(static_cast<std::uint32_t>(w.members.size()));
  w.begin.resize(np + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    w.begin[p] = static_cast<std::uint32_t>(w.list.size());
    w.list.insert(w.list.end(), per[p].begin(), per[p].end());
  }
  w.begin[np] = static_cast<std::uint32_t>(w.list.size());
  return w;
}

/// True when every reachable marking can be a bit set as far as the static data goes.
bool bit_store_possible(const net::CompiledNet& net) {
  for (std::size_t p = 0; p < net.place_count(); ++p) {
    if (net.initial[p] > 1) return false;
    if (net.semantics == net::Semantics::CE && net.capacity[p] != 1) return false;
  }
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto* arcs : {&net.inputs[t], &net.outputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) {
        if (a.weight != 1) return false;
      }
    }
    // A place both consumed and produced with another weight stays a plain input and output.
    for (const auto& in : net.inputs[t]) {
      for (const auto& out : net.outputs[t]) {
        if (in.place == out.place) return false;
      }
    }
  }
  return true;
}

struct Overflow {};  // a firing would put a second token in a place: the bit store does not fit

constexpr net::TransitionId NONE = UINT32_MAX;  // no transition (yet): a group without an enabled member, a gap in a table

}  // namespace

/// The exploration loop, specialised for the marking representation.
template <typename Mode>
class Explorer {
 public:
  Explorer(const net::CompiledNet& net, const ExploreOptions& options, StateSpace& out)
      : net_(net), options_(options), out_(out), mode_(net) {}

  void run() {
    out_.places_ = static_cast<std::uint32_t>(net_.place_count());
    out_.gate_blocked_ = blocked_by_gates(net_, options_.fixed_gates);
    watch_ = make_watch(net_, out_.gate_blocked_);
    mode_.use_groups(watch_.member_begin, watch_.members);
    out_.store_ = std::make_unique<StateSpace::Store>(mode_.stride());
    if constexpr (Mode::INCREMENTAL_HASH) out_.store_->use_zobrist(mode_.zobrist_keys());
    StateSpace::Store& store = *out_.store_;
    const bool parents = options_.keep_parents || Mode::NEEDS_PARENTS;
    // The store's stride is at least one byte (a net without places still has its one, empty marking).
    const std::size_t stride = store.stride();
    std::vector<std::uint8_t> initial(stride, 0);
    mode_.encode_initial(initial.data());
    store.find_or_insert(initial.data(), store.hash(initial.data()), true);
    if (parents) {
      out_.parent_.push_back(0);
      out_.parent_transition_.push_back(0);
    }
    mode_.observe_new(initial.data());
    const std::uint64_t limit = std::min<std::uint64_t>(options_.max_states == 0 ? UINT64_MAX : options_.max_states,
                                                        StateSpace::Store::MAX_STATES);
    if (options_.threads > 1) {
      run_parallel(limit, parents);
    } else {
      run_serial(limit, parents);
    }
    if (options_.keep_graph) {
      // Close the CSR; a state cut off by the limit keeps the arcs found so far.
      out_.edge_begin_.push_back(out_.edges_);
    }
  }

 private:
  void run_serial(std::uint64_t limit, bool parents) {
    StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    std::uint64_t next_report = CHUNK_STATES;
    bool stop = false;
    typename Mode::Marking cur{};
    typename Mode::Marking next{};
    // Successors of a state are made first and looked up afterwards, and those of the next state are made in
    // between, so the table lines and markings a lookup needs are prefetched well before it reads them. (A
    // third stage, making successors two states ahead, measured no faster.)
    Batch batches[2];
    Batch* now = &batches[0];
    Batch* ahead = &batches[1];
    bool ahead_ready = false;
    for (std::uint64_t s = 0; s < store.size() && !stop; ++s) {
      if (options_.keep_graph) out_.edge_begin_.push_back(out_.edges_);
      if (ahead_ready) {
        std::swap(now, ahead);  // the pointers: swapping the batches would move their vectors
      } else {
        now->clear();
        successors(static_cast<StateId>(s), cur, next, *now);
      }
      for (std::size_t k = 0; k < now->count; ++k) store.prefetch_marking(now->hashes[k]);
      ahead_ready = s + 1 < store.size();
      if (ahead_ready) {
        ahead->clear();
        successors(static_cast<StateId>(s + 1), cur, next, *ahead);
      }
      for (std::size_t k = 0; k < now->count; ++k) {
        const net::TransitionId t = now->fired[k];
        const std::uint8_t* packed_next = now->bytes.data() + k * stride;
        const bool room = store.size() < limit;
        auto [target, inserted] = store.find_or_insert(packed_next, now->hashes[k], room);
        if (target == UINT32_MAX) {
          out_.partial_ = true;
          stop = true;
          break;
        }
        if (!record(static_cast<StateId>(s), t, now->also_of(k), target, inserted, packed_next, parents)) {
          stop = true;
          break;
        }
      }
      if (options_.progress && store.size() >= next_report) {
        next_report = store.size() + CHUNK_STATES;
        options_.progress(store.size(), out_.edges_, store.bytes());
      }
    }
  }

  /// Records the arc source -t-> target and those of the transitions `also` that make the same successor (and,
  /// for a new target, its parent: t); false when exploration must stop because the new marking shows the net
  /// unbounded.
  bool record(StateId source, net::TransitionId t, std::span<const net::TransitionId> also, StateId target, bool inserted,
              const std::uint8_t* bytes, bool parents) {
    out_.edges_ += 1 + also.size();
    if (options_.keep_graph) {
      out_.edge_target_.push_back(target);
      out_.edge_transition_.push_back(t);
      for (const net::TransitionId u : also) {
        out_.edge_target_.push_back(target);
        out_.edge_transition_.push_back(u);
      }
    }
    if (!inserted) return true;
    if (parents) {
      out_.parent_.push_back(source);
      out_.parent_transition_.push_back(t);
    }
    return !(mode_.observe_new(bytes) && check_unbounded(target));
  }

  /// Successor markings packed `stride` apart (with MARKING_SLACK bytes past them), their hashes and the transitions fired
  /// (a group's first enabled member in `each_enabled`'s order, the parent of a new state; then in `also` its
  /// other enabled members); the first `count` entries are valid. Grown, never shrunk: the search writes by index.
  struct Batch {
    std::vector<std::uint8_t> bytes;
    std::vector<std::uint64_t> hashes;
    std::vector<net::TransitionId> fired;
    std::vector<std::uint32_t> also_end;  // per entry: its members end at also[also_end]
    std::vector<net::TransitionId> also;
    std::size_t count = 0;
    std::size_t also_count = 0;
    void clear() {
      count = 0;
      also_count = 0;
    }
    /// The other members that entry k stands for.
    [[nodiscard]] std::span<const net::TransitionId> also_of(std::size_t k) const {
      const std::uint32_t first = k == 0 ? 0 : also_end[k - 1];
      return {also.data() + first, also_end[k] - first};
    }
    /// Room for `more` successors and as many other members after those held now.
    void make_room(std::size_t more, std::size_t stride) {
      if (also_count + more > also.size()) also.resize(std::max(also_count + more, also.size() * 2));
      if (count + more <= fired.size()) return;
      const std::size_t n = std::max<std::size_t>(count + more, fired.size() * 2);
      bytes.resize(n * stride + MARKING_SLACK);
      hashes.resize(n);
      fired.resize(n);
      also_end.resize(n);
    }
  };

  /// Appends the successors of state s to `out` (their table slots prefetched). @note Only reads the store.
  void successors(StateId s, typename Mode::Marking& cur, typename Mode::Marking& next, Batch& out) const {
    const StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    mode_.load(store.at(s), cur);
    std::uint64_t cur_hash = 0;
    if constexpr (Mode::INCREMENTAL_HASH) cur_hash = store.hash(store.at(s));
    // A state has at most one successor per transition: room for all, then plain pointers (the compiler cannot
    // keep a vector's data pointer in a register across the byte stores).
    out.make_room(net_.transition_count(), stride);
    std::uint8_t* const bytes = out.bytes.data();
    std::uint64_t* const hashes = out.hashes.data();
    net::TransitionId* const fired = out.fired.data();
    std::uint32_t* const also_end = out.also_end.data();
    net::TransitionId* const also = out.also.data();
    std::size_t k = out.count;
    auto a = static_cast<std::uint32_t>(out.also_count);
    const auto kernel = mode_.kernel();
    const auto prefetch = store.prefetcher();
    const std::uint32_t* const watch_begin = watch_.begin.data();
    const std::uint32_t* const watch_list = watch_.list.data();
    const std::uint32_t* const member_begin = watch_.member_begin.data();
    const net::TransitionId* const members = watch_.members.data();
    auto expand = [&](const typename Mode::Marking& c, typename Mode::Marking& n) __attribute__((always_inline)) {
      auto try_group = [&](std::uint32_t g) __attribute__((always_inline)) {
        net::TransitionId t = NONE;
        kernel.each_enabled(g, members + member_begin[g], members + member_begin[g + 1], c,
                            [&](net::TransitionId u) __attribute__((always_inline)) {
                              if (t == NONE) {
                                t = u;
                              } else {
                                also[a++] = u;
                              }
                            });
        if (t == NONE) return;
        also_end[k] = a;
        kernel.fire(t, c, n);
        std::uint8_t* packed_next = bytes + k * stride;
        mode_.store(n, packed_next);
        std::uint64_t h = 0;
        if constexpr (Mode::INCREMENTAL_HASH) {
          h = cur_hash ^ kernel.hash_delta(t);
        } else {
          h = store.hash(packed_next);
        }
        prefetch(h);
        hashes[k] = h;
        fired[k] = t;
        ++k;
      };
      mode_.for_each_marked(c, [&](net::PlaceId p) {
        for (std::uint32_t i = watch_begin[p]; i < watch_begin[p + 1]; ++i) try_group(watch_list[i]);
      });
      for (std::uint32_t g : watch_.always) try_group(g);
    };
    if constexpr (std::is_trivially_copyable_v<typename Mode::Marking>) {
      // Copies whose address never escapes: the compiler keeps a bit-set marking in registers.
      const typename Mode::Marking c = cur;
      typename Mode::Marking n{};
      expand(c, n);
    } else {
      expand(cur, next);
    }
    out.count = k;
    out.also_count = a;
  }

  /// The successors one worker made for a slice of states, with what it found of them in the store.
  struct Slice {
    Batch successors;
    std::vector<StateId> known;           // UINT32_MAX: not in the store when the block began
    std::vector<std::uint32_t> begin;     // per state of the slice, into the lists above (plus one end)
    bool overflow = false;
  };

  /// Expands states [first, last) into `out` without writing to the store.
  void expand_slice(std::uint64_t first, std::uint64_t last, Slice& out) noexcept {
    const StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    Batch& batch = out.successors;
    batch.clear();
    out.known.clear();
    out.begin.clear();
    out.overflow = false;
    typename Mode::Marking cur{};
    typename Mode::Marking next{};
    try {
      // As in the serial search, the next state's successors are made between a state's prefetches and its
      // lookups.
      if (first < last) successors(static_cast<StateId>(first), cur, next, batch);
      std::size_t from = 0;
      for (std::uint64_t s = first; s < last; ++s) {
        const std::size_t to = batch.count;
        out.begin.push_back(static_cast<std::uint32_t>(from));
        for (std::size_t k = from; k < to; ++k) store.prefetch_marking(batch.hashes[k]);
        if (s + 1 < last) successors(static_cast<StateId>(s + 1), cur, next, batch);
        for (std::size_t k = from; k < to; ++k) {
          out.known.push_back(store.find(batch.bytes.data() + k * stride, batch.hashes[k]));
        }
        from = to;
      }
    } catch (const Overflow&) {
      out.overflow = true;
    }
    out.begin.push_back(static_cast<std::uint32_t>(batch.count));
  }

  /// Blocks of consecutive states are expanded by all threads at once (the store is only read), then merged
  /// on this thread in state order: the successors the workers did not find are inserted exactly as the
  /// serial loop would, so numbering, arcs and parents do not depend on the thread count.
  void run_parallel(std::uint64_t limit, bool parents) {
    StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    const unsigned n = options_.threads;
    constexpr std::uint64_t PER_THREAD = 2048;
    std::vector<Slice> slices(n);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges(n);
    std::atomic<bool> done{false};
    std::barrier sync(static_cast<std::ptrdiff_t>(n));
    std::vector<std::thread> workers;
    workers.reserve(n - 1);
    for (unsigned w = 1; w < n; ++w) {
      workers.emplace_back([&, w] {
        while (true) {
          sync.arrive_and_wait();
          if (done.load(std::memory_order_relaxed)) return;
          expand_slice(ranges[w].first, ranges[w].second, slices[w]);
          sync.arrive_and_wait();
        }
      });
    }
    bool overflow = false;
    bool stop = false;
    std::uint64_t next_report = CHUNK_STATES;
    std::uint64_t s = 0;
    while (s < store.size() && !stop) {
      // A block no larger than what is already stored, so each thread gets a fair share.
      const std::uint64_t block = std::min<std::uint64_t>(store.size() - s, PER_THREAD * n);
      for (unsigned w = 0; w < n; ++w) {
        ranges[w] = {s + block * w / n, s + block * (w + 1) / n};
      }
      sync.arrive_and_wait();
      expand_slice(ranges[0].first, ranges[0].second, slices[0]);
      sync.arrive_and_wait();
      for (unsigned w = 0; w < n && !stop; ++w) {
        Slice& slice = slices[w];
        if (slice.overflow) {
          overflow = true;
          stop = true;
          break;
        }
        for (std::uint64_t u = ranges[w].first; u < ranges[w].second && !stop; ++u) {
          const std::size_t i = u - ranges[w].first;
          if (options_.keep_graph) out_.edge_begin_.push_back(out_.edges_);
          const std::uint32_t k0 = slice.begin[i];
          const std::uint32_t k1 = slice.begin[i + 1];
          const Batch& batch = slice.successors;
          for (std::uint32_t k = k0; k < k1; ++k) {
            if (slice.known[k] == UINT32_MAX) store.prefetch(batch.hashes[k]);
          }
          for (std::uint32_t k = k0; k < k1; ++k) {
            const net::TransitionId t = batch.fired[k];
            StateId target = slice.known[k];
            bool inserted = false;
            if (target == UINT32_MAX) {
              const bool room = store.size() < limit;
              std::tie(target, inserted) = store.find_or_insert(batch.bytes.data() + std::size_t{k} * stride,
                                                                batch.hashes[k], room);
              if (target == UINT32_MAX) {
                out_.partial_ = true;
                stop = true;
                break;
              }
            }
            if (!record(static_cast<StateId>(u), t, batch.also_of(k), target, inserted,
                        batch.bytes.data() + std::size_t{k} * stride, parents)) {
              stop = true;
              break;
            }
          }
        }
      }
      s += block;
      if (options_.progress && store.size() >= next_report) {
        next_report = store.size() + CHUNK_STATES;
        options_.progress(store.size(), out_.edges_, store.bytes());
      }
    }
    done.store(true, std::memory_order_relaxed);
    sync.arrive_and_wait();
    for (auto& w : workers) w.join();
    if (overflow) throw Overflow{};
  }

  /// Whether new state `s` strictly covers an ancestor on its BFS path (then the path between them pumps).
  bool check_unbounded(StateId s) {
    if constexpr (!Mode::NEEDS_PARENTS) {
      (void)s;
      return false;
    } else {
      std::vector<std::uint32_t> top;
      std::vector<std::uint32_t> anc;
      out_.marking(s, top);
      StateId a = s;
      std::vector<net::TransitionId> pump;
      while (a != 0) {
        pump.push_back(out_.parent_transition_[a]);
        a = out_.parent_[a];
        out_.marking(a, anc);
        bool covers = true;
        bool strict = false;
        for (std::size_t p = 0; p < top.size(); ++p) {
          if (top[p] < anc[p]) {
            covers = false;
            break;
          }
          strict = strict || top[p] > anc[p];
        }
        if (covers && strict) {
          UnboundedWitness w;
          for (std::size_t p = 0; p < top.size(); ++p) {
            if (top[p] > anc[p]) w.places.push_back(static_cast<net::PlaceId>(p));
          }
          w.prefix = out_.witness(a);
          std::reverse(pump.begin(), pump.end());
          w.pump = std::move(pump);
          out_.unbounded_ = std::move(w);
          return true;
        }
      }
      return false;
    }
  }

  const net::CompiledNet& net_;
  const ExploreOptions& options_;
  StateSpace& out_;
  Mode mode_;
  Watch watch_;
};

namespace {

constexpr std::size_t MAX_WORDS = 64;  // the bit store handles nets up to 4096 places

/// 1-safe markings as bit sets; enabledness and firing are word operations on precomputed masks.
/// W > 0 fixes the number of 64-bit words at compile time (nets up to 256 places, the common case), so
/// the word loops unroll and the enabled test runs without branches; W = 0 takes it from the net.
template <std::uint32_t W>
class BitMode {
 public:
  static constexpr bool NEEDS_PARENTS = false;
  static constexpr bool INCREMENTAL_HASH = true;
  struct Marking {
    std::uint64_t w[W == 0 ? MAX_WORDS : W];
  };

  explicit BitMode(const net::CompiledNet& net)
      : words_(static_cast<std::uint32_t>(std::max<std::size_t>((net.place_count() + 63) / 64, 1))),
        stride_(static_cast<std::uint32_t>((net.place_count() + 7) / 8)),
        last_word_(stride_ % 8 == 0 ? (stride_ == 0 ? 0 : ~std::uint64_t{0})
                                    : (std::uint64_t{1} << (8 * (stride_ % 8))) - 1),
        initial_(net.initial) {
    const std::size_t nt = net.transition_count();
    // need and forbid of one transition side by side: one cache line holds everything its test reads.
    test_.assign(nt * 2 * words_, 0);
    clear_.assign(nt * words_, ~std::uint64_t{0});
    set_.assign(nt * words_, 0);
    overflow_check_ = net.semantics == net::Semantics::PT;
    std::uint64_t seed = 0x243F6A8885A308D3ULL;
    keys_.resize(std::size_t{std::max<std::uint32_t>(stride_, 1)} * 8);  // never empty: the store hashes with it
    for (auto& k : keys_) {
      seed += 0x9E3779B97F4A7C15ULL;  // splitmix64
      k = mix(seed);
    }
    delta_.assign(nt, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      // A firing clears its inputs (marked) and sets its outputs (empty, or the bit store is abandoned).
      for (const auto& a : net.inputs[t]) delta_[t] ^= keys_[a.place];
      for (const auto& a : net.outputs[t]) delta_[t] ^= keys_[a.place];
    }
    auto bit = [](std::vector<std::uint64_t>& v, std::size_t t, std::uint32_t words, net::PlaceId p, bool on) {
      if (on) {
        v[t * words + p / 64] |= std::uint64_t{1} << (p % 64);
      } else {
        v[t * words + p / 64] &= ~(std::uint64_t{1} << (p % 64));
      }
    };
    for (std::size_t t = 0; t < nt; ++t) {
      auto need = [&](net::PlaceId p) { bit(test_, 2 * t, words_, p, true); };
      auto forbid = [&](net::PlaceId p) { bit(test_, 2 * t + 1, words_, p, true); };
      for (const auto& a : net.inputs[t]) {
        need(a.place);
        bit(clear_, t, words_, a.place, false);
      }
      for (const auto& a : net.reads[t]) need(a.place);
      for (const auto& a : net.outputs[t]) {
        bit(set_, t, words_, a.place, true);
        // ce: an output that is not also an input must be empty (paper eq. 1).
        if (net.semantics == net::Semantics::CE) forbid(a.place);
      }
      for (const auto& g : net.permissive[t]) {
        if (g.kind == net::GateKind::PLACE) need(g.index);
      }
      for (const auto& g : net.inhibitive[t]) {
        if (g.kind == net::GateKind::PLACE) forbid(g.index);
      }
    }
  }

  [[nodiscard]] std::uint32_t stride() const { return stride_; }
  [[nodiscard]] std::vector<std::uint64_t> zobrist_keys() const { return keys_; }
  /// Per group of transitions, the places all of its members need marked and need empty, and, when each member
  /// needs just one place more and no two the same (a guard unfolded per value it reads), which member that
  /// place enables: the marked ones among those places then name the enabled members without testing each.
  void use_groups(const std::vector<std::uint32_t>& member_begin, const std::vector<net::TransitionId>& members) {
    const std::size_t groups = member_begin.size() - 1;
    const std::size_t span = 2 * std::size_t{words_};
    group_test_.assign(groups * span, ~std::uint64_t{0});
    pick_mask_.assign(groups * words_, 0);
    pick_low_.assign(groups, 0);
    pick_offset_.assign(groups, NO_PICK);
    for (std::size_t g = 0; g < groups; ++g) {
      std::uint64_t* common = group_test_.data() + g * span;
      for (std::uint32_t i = member_begin[g]; i < member_begin[g + 1]; ++i) {
        for (std::size_t k = 0; k < span; ++k) common[k] &= test_[std::size_t{members[i]} * span + k];
      }
      if (member_begin[g + 1] - member_begin[g] < 2) continue;
      std::vector<std::pair<net::PlaceId, net::TransitionId>> picked;
      for (std::uint32_t i = member_begin[g]; i < member_begin[g + 1]; ++i) {
        const std::uint64_t* own = test_.data() + std::size_t{members[i]} * span;
        std::uint32_t needs = 0;    // places it needs marked that not every member needs
        std::uint32_t forbids = 0;  // places it needs empty that not every member needs
        net::PlaceId place = 0;
        for (std::uint32_t k = 0; k < words_; ++k) {
          const std::uint64_t need = own[k] & ~common[k];
          needs += static_cast<std::uint32_t>(__builtin_popcountll(need));
          forbids += static_cast<std::uint32_t>(__builtin_popcountll(own[words_ + k] & ~common[words_ + k]));
          if (need != 0) place = k * 64 + static_cast<net::PlaceId>(__builtin_ctzll(need));
        }
        if (needs != 1 || forbids != 0) break;
        picked.emplace_back(place, members[i]);
      }
      if (picked.size() != member_begin[g + 1] - member_begin[g]) continue;
      std::sort(picked.begin(), picked.end());
      const net::PlaceId low = picked.front().first;
      const net::PlaceId high = picked.back().first;
      bool distinct = high - low < 1024;
      for (std::size_t i = 1; i < picked.size() && distinct; ++i) distinct = picked[i].first != picked[i - 1].first;
      if (!distinct) continue;
      pick_low_[g] = low;
      pick_offset_[g] = static_cast<std::uint32_t>(pick_table_.size());
      pick_table_.resize(pick_table_.size() + (high - low + 1), NONE);
      for (const auto& [place, t] : picked) {
        pick_table_[pick_offset_[g] + place - low] = t;
        pick_mask_[g * words_ + place / 64] |= std::uint64_t{1} << (place % 64);
      }
    }
  }
  void encode_initial(std::uint8_t* out) const {
    for (std::size_t p = 0; p < initial_.size(); ++p) {
      if (initial_[p] != 0) out[p / 8] = static_cast<std::uint8_t>(out[p / 8] | (1U << (p % 8)));
    }
  }
  static bool observe_new(const std::uint8_t* /*bytes*/) { return false; }
  void load(const std::uint8_t* bytes, Marking& m) const {
    if constexpr (W != 0) {
      // Whole words, then the bytes past the marking cleared: no call to memcpy with a length known at run time.
      for (std::uint32_t k = 0; k < W; ++k) std::memcpy(&m.w[k], bytes + std::size_t{k} * 8, 8);
      m.w[W - 1] &= last_word_;
    } else {
      for (std::uint32_t k = 0; k < words(); ++k) m.w[k] = 0;
      std::memcpy(m.w, bytes, stride_);
    }
  }
  /// Writes the packed marking; may write up to 7 bytes past the stride (the batch buffer has slack).
  void store(const Marking& m, std::uint8_t* bytes) const {
    for (std::uint32_t k = 0; k < words(); ++k) std::memcpy(bytes + std::size_t{k} * 8, &m.w[k], 8);
  }
  template <typename F>
  void for_each_marked(const Marking& m, F&& f) const {
    for (std::uint32_t k = 0; k < words(); ++k) {
      std::uint64_t w = m.w[k];
      while (w != 0) {
        const int b = __builtin_ctzll(w);
        w &= w - 1;
        f(static_cast<net::PlaceId>(k * 64 + static_cast<std::uint32_t>(b)));
      }
    }
  }
  /// What a successor computation reads, as plain pointers: a caller keeps them in registers across its byte
  /// stores (which may alias anything, so a vector's data pointer would be loaded again after each).
  struct Kernel {
    const std::uint64_t* test;  ///< per transition: need, then forbid
    const std::uint64_t* group_test;  ///< per group: what all of its members need, then forbid
    const std::uint64_t* pick_mask;   ///< per group: the places that each enable one member (none: test each)
    const net::PlaceId* pick_low;
    const std::uint32_t* pick_offset;  ///< per group into pick_table, whose entry place - pick_low is the member
    const net::TransitionId* pick_table;
    const std::uint64_t* clear;
    const std::uint64_t* set;
    const std::uint64_t* delta;
    std::uint32_t words_;
    bool overflow_check;

    [[nodiscard]] std::uint32_t words() const {
      if constexpr (W != 0) {
        return W;
      } else {
        return words_;
      }
    }
    [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const {
      return passes(test + std::size_t{t} * 2 * words(), m);
    }
    /// Calls f with each enabled member of group g ([first, last)): in id order, or for a group read off the
    /// marking in the order of the places that enable its members.
    template <typename F>
    __attribute__((always_inline)) void each_enabled(std::uint32_t g, const net::TransitionId* first,
                                                     const net::TransitionId* last, const Marking& m, F&& f) const {
      // What every member needs, tested once: the group of a process that is elsewhere fails here. (A single
      // transition's own test is all there is to it.)
      if (last - first > 1 && !passes(group_test + std::size_t{g} * 2 * words(), m)) return;
      if (pick_offset[g] == NO_PICK) {  // so is every single transition
        for (; first != last; ++first) {
          if (enabled(*first, m)) f(*first);
        }
        return;
      }
      const std::uint64_t* mask = pick_mask + std::size_t{g} * words();
      const net::TransitionId* table = pick_table + pick_offset[g];
      const net::PlaceId low = pick_low[g];
      for (std::uint32_t k = 0; k < words(); ++k) {
        std::uint64_t hits = m.w[k] & mask[k];
        while (hits != 0) {
          const auto b = static_cast<std::uint32_t>(__builtin_ctzll(hits));
          hits &= hits - 1;
          f(table[k * 64 + b - low]);
        }
      }
    }
    [[nodiscard]] bool passes(const std::uint64_t* need, const Marking& m) const {
      const std::uint64_t* forbid = need + words();
      if constexpr (W != 0) {
        std::uint64_t bad = 0;
        for (std::uint32_t k = 0; k < W; ++k) bad |= ((m.w[k] & need[k]) ^ need[k]) | (m.w[k] & forbid[k]);
        return bad == 0;
      } else {
        for (std::uint32_t k = 0; k < words_; ++k) {
          if ((m.w[k] & need[k]) != need[k] || (m.w[k] & forbid[k]) != 0) return false;
        }
        return true;
      }
    }
    void fire(net::TransitionId t, const Marking& m, Marking& out) const {
      const std::uint64_t* c = clear + std::size_t{t} * words();
      const std::uint64_t* s = set + std::size_t{t} * words();
      std::uint64_t clash = 0;
      for (std::uint32_t k = 0; k < words(); ++k) {
        const std::uint64_t kept = m.w[k] & c[k];
        clash |= kept & s[k];
        out.w[k] = kept | s[k];
      }
      if (overflow_check && clash != 0) throw Overflow{};
    }
    [[nodiscard]] std::uint64_t hash_delta(net::TransitionId t) const { return delta[t]; }
  };
  [[nodiscard]] Kernel kernel() const {
    return {test_.data(),      group_test_.data(), pick_mask_.data(), pick_low_.data(), pick_offset_.data(),
            pick_table_.data(), clear_.data(),      set_.data(),       delta_.data(),    words_,
            overflow_check_};
  }

 private:
  std::uint32_t words_;
  std::uint32_t stride_;
  std::uint64_t last_word_;  ///< the bytes of the last word that belong to the marking
  std::vector<std::uint32_t> initial_;
  [[nodiscard]] std::uint32_t words() const {
    if constexpr (W != 0) {
      return W;
    } else {
      return words_;
    }
  }

  std::vector<std::uint64_t> test_, clear_, set_;
  static constexpr std::uint32_t NO_PICK = UINT32_MAX;
  std::vector<std::uint64_t> group_test_;
  std::vector<std::uint64_t> pick_mask_;
  std::vector<net::PlaceId> pick_low_;
  std::vector<std::uint32_t> pick_offset_;
  std::vector<net::TransitionId> pick_table_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint64_t> delta_;
  bool overflow_check_ = false;
};

/// k-bounded markings as 32-bit counts per place.
class CountMode {
 public:
  static constexpr bool NEEDS_PARENTS = true;
  static constexpr bool INCREMENTAL_HASH = false;
  static std::vector<std::uint64_t> zobrist_keys() { return {}; }
  static void use_groups(const std::vector<std::uint32_t>& /*member_begin*/,
                         const std::vector<net::TransitionId>& /*members*/) {}
  struct Marking {
    std::vector<std::uint32_t> c;
  };

  explicit CountMode(const net::CompiledNet& net) : net_(net), max_seen_(net.place_count(), 0) {}

  [[nodiscard]] std::uint32_t stride() const {
    return static_cast<std::uint32_t>(net_.place_count() * sizeof(std::uint32_t));
  }
  void encode_initial(std::uint8_t* out) const {
    std::memcpy(out, net_.initial.data(), net_.place_count() * sizeof(std::uint32_t));
  }
  /// Records the counts of a new state; true when some place reached a count never seen before.
  bool observe_new(const std::uint8_t* bytes) {
    bool fresh_max = false;
    for (std::size_t p = 0; p < max_seen_.size(); ++p) {
      std::uint32_t v = 0;
      std::memcpy(&v, bytes + p * sizeof(std::uint32_t), sizeof v);
      if (v > max_seen_[p]) {
        max_seen_[p] = v;
        fresh_max = true;
      }
    }
    return fresh_max;
  }
  void load(const std::uint8_t* bytes, Marking& m) const {
    m.c.resize(net_.place_count());
    std::memcpy(m.c.data(), bytes, net_.place_count() * sizeof(std::uint32_t));
  }
  void store(const Marking& m, std::uint8_t* bytes) const {
    std::memcpy(bytes, m.c.data(), m.c.size() * sizeof(std::uint32_t));
  }
  template <typename F>
  void for_each_marked(const Marking& m, F&& f) const {
    for (std::size_t p = 0; p < m.c.size(); ++p) {
      if (m.c[p] != 0) f(static_cast<net::PlaceId>(p));
    }
  }
  [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const {
    for (const auto& a : net_.inputs[t]) {
      if (m.c[a.place] < a.weight) return false;
    }
    for (const auto& a : net_.reads[t]) {
      if (m.c[a.place] < a.weight) return false;
    }
    for (const auto& g : net_.permissive[t]) {
      if (g.kind == net::GateKind::PLACE && m.c[g.index] == 0) return false;
    }
    for (const auto& g : net_.inhibitive[t]) {
      if (g.kind == net::GateKind::PLACE && m.c[g.index] != 0) return false;
    }
    for (const auto& a : net_.outputs[t]) {
      const std::uint64_t after = std::uint64_t{m.c[a.place]} + a.weight;
      if (net_.capacity[a.place] != net::UNBOUNDED && !consumes(t, a.place) && after > net_.capacity[a.place]) {
        return false;
      }
    }
    return true;
  }
  /// The successor computation's view of this mode (BitMode's shape).
  struct Kernel {
    const CountMode* mode;
    [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const { return mode->enabled(t, m); }
    template <typename F>
    void each_enabled(std::uint32_t /*g*/, const net::TransitionId* first, const net::TransitionId* last, const Marking& m,
                      F&& f) const {
      for (; first != last; ++first) {
        if (enabled(*first, m)) f(*first);
      }
    }
    void fire(net::TransitionId t, const Marking& m, Marking& out) const { mode->fire(t, m, out); }
    [[nodiscard]] static std::uint64_t hash_delta(net::TransitionId /*t*/) { return 0; }
  };
  [[nodiscard]] Kernel kernel() const { return {this}; }
  void fire(net::TransitionId t, const Marking& m, Marking& out) const {
    out.c = m.c;
    for (const auto& a : net_.inputs[t]) out.c[a.place] -= a.weight;
    for (const auto& a : net_.outputs[t]) {
      const std::uint64_t after = std::uint64_t{out.c[a.place]} + a.weight;
      // Far beyond any bound a cell needs; the pump check reports long before this on real nets.
      out.c[a.place] = after >= (1ULL << 31) ? (1U << 31) : static_cast<std::uint32_t>(after);
    }
  }

 private:
  [[nodiscard]] bool consumes(net::TransitionId t, net::PlaceId p) const {
    return std::any_of(net_.inputs[t].begin(), net_.inputs[t].end(),
                       [&](const net::WeightedPlace& a) { return a.place == p; });
  }

  const net::CompiledNet& net_;
  std::vector<std::uint32_t> max_seen_;
};

}  // namespace

StateSpace StateSpace::explore(const net::CompiledNet& net, const ExploreOptions& options) {
  if (bit_store_possible(net) && (net.place_count() + 63) / 64 <= MAX_WORDS) {
    StateSpace out;
    out.bit_store_ = true;
    try {
      switch (std::max<std::size_t>((net.place_count() + 63) / 64, 1)) {
        case 1:
          Explorer<BitMode<1>>(net, options, out).run();
          break;
        case 2:
          Explorer<BitMode<2>>(net, options, out).run();
          break;
        case 3:
          Explorer<BitMode<3>>(net, options, out).run();
          break;
        case 4:
          Explorer<BitMode<4>>(net, options, out).run();
          break;
        default:
          Explorer<BitMode<0>>(net, options, out).run();
      }
      return out;
    } catch (const Overflow&) {
      // A second token in a place: start again with counts.
    }
  }
  StateSpace out;
  out.bit_store_ = false;
  Explorer<CountMode>(net, options, out).run();
  return out;
}

std::pair<std::uint64_t, std::uint64_t> explore_baseline(const net::CompiledNet& net) {
  const std::size_t np = net.place_count();
  const std::size_t nt = net.transition_count();
  const std::size_t words = (np + 63) / 64;
  using Bits = std::vector<std::uint64_t>;
  struct BitsHash {
    std::size_t operator()(const Bits& b) const {
      std::size_t h = 0;
      for (auto w : b) h ^= std::hash<std::uint64_t>{}(w) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      return h;
    }
  };
  std::vector<Bits> need(nt, Bits(words, 0));
  std::vector<Bits> pre(nt, Bits(words, 0));
  std::vector<Bits> post(nt, Bits(words, 0));
  for (std::size_t t = 0; t < nt; ++t) {
    for (const auto& a : net.inputs[t]) {
      need[t][a.place / 64] |= 1ULL << (a.place % 64);
      pre[t][a.place / 64] |= 1ULL << (a.place % 64);
    }
    for (const auto& a : net.reads[t]) need[t][a.place / 64] |= 1ULL << (a.place % 64);
    for (const auto& a : net.outputs[t]) post[t][a.place / 64] |= 1ULL << (a.place % 64);
  }
  Bits initial(words, 0);
  for (std::size_t p = 0; p < np; ++p) {
    if (net.initial[p] != 0) initial[p / 64] |= 1ULL << (p % 64);
  }
  std::unordered_set<Bits, BitsHash> seen;
  std::vector<Bits> queue;
  seen.insert(initial);
  queue.push_back(initial);
  std::uint64_t edges = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Bits m = queue[head];
    for (std::size_t t = 0; t < nt; ++t) {
      bool ok = true;
      for (std::size_t k = 0; k < words && ok; ++k) ok = (m[k] & need[t][k]) == need[t][k];
      if (!ok) continue;
      Bits next(words);
      for (std::size_t k = 0; k < words; ++k) next[k] = (m[k] & ~pre[t][k]) | post[t][k];
      ++edges;
      if (seen.insert(next).second) queue.push_back(std::move(next));
    }
  }
  return {seen.size(), edges};
}

}  // namespace cellnet::analysis
