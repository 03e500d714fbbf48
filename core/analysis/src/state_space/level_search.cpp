// SPDX-License-Identifier: Apache-2.0
#include "state_space/level_search.hpp"

#include <algorithm>
#include <cstring>
#include <new>
#include <utility>

#include "state_space/reserved_buffer.hpp"
#include "state_space/store.hpp"

namespace cellnet::analysis::state_space {
namespace {

/// A successor's first firing, the order one thread meets it in: its parent, then its place among the
/// parent's successors.
std::uint64_t key_of(StateId parent, std::size_t k) {
  return (std::uint64_t{parent} << 32) | k;
}

/// In a part's log: a successor sent to part u as entry i of its batch (else the successor's number in the
/// part's own store).
constexpr std::uint64_t SENT = 1ULL << 63;
std::uint64_t sent_ref(std::size_t u, std::size_t i) {
  return SENT | (std::uint64_t{u} << 48) | i;
}

/// Levels smaller than this run on the calling thread alone: a round of the crew costs more than they do.
constexpr std::uint64_t SMALL_LEVEL = 256;
/// Lookups of what was sent are prefetched this many ahead (the slot twice as far, the marking it points at
/// this far).
constexpr std::size_t AHEAD = 16;

/// Prefetches the store's table slot of hash `h`. The empty asm keeps it: GCC drops a loop that does nothing
/// but prefetch (measured: the slots of a state's successors were never prefetched, and each lookup waited).
inline void prefetch_slot(const StateSpace::Store& store, std::uint64_t h) {
  store.prefetch(h);
  asm volatile("" : : "r"(h));
}

/// Copies a marking a word at a time, up to 7 bytes past its end (both have MARKING_SLACK bytes there): no
/// call to memcpy for a length known only at run time.
inline void copy_marking(std::uint8_t* to, const std::uint8_t* from, std::size_t stride) {
  for (std::size_t i = 0; i < stride; i += 8) std::memcpy(to + i, from + i, 8);
}

/// A state of a part's level: its number in the part's store and its state number.
struct LevelState {
  StateId local;
  StateId number;
};

/// A level's states are expanded in state order, which is not the order their part stored them in: their
/// markings are prefetched this many states ahead.
constexpr std::size_t MARKING_AHEAD = 4;

}  // namespace

/// The successors a part sends to another, in the order it made them, and what the other found them to be
/// (its own store's number for each, written by the receiver in round 2). The transitions only for parents,
/// the replies only for arcs: every byte written here is read by another processor.
struct Outbox {
  ReservedArray<std::uint8_t> bytes{true};
  ReservedArray<std::uint64_t> hashes{true};
  ReservedArray<std::uint64_t> keys{true};
  ReservedArray<net::TransitionId> fired;
  ReservedArray<StateId> reply;
  std::size_t count = 0;
  std::size_t room = 0;
  bool with_fired = false;
  bool with_reply = false;

  void clear() { count = 0; }
  /// Appends a successor; returns its index.
  std::size_t add(const std::uint8_t* marking, std::size_t stride, std::uint64_t h, std::uint64_t key,
                  net::TransitionId t) {
    if (count == room) {
      room = std::max<std::size_t>(4096, 2 * room);
      bytes.ensure(room * stride + MARKING_SLACK);
      hashes.ensure(room);
      keys.ensure(room);
      if (with_fired) fired.ensure(room);
      if (with_reply) reply.ensure(room);
    }
    copy_marking(&bytes[count * stride], marking, stride);
    hashes[count] = h;
    keys[count] = key;
    if (with_fired) fired[count] = t;
    return count++;
  }
};

/// What one thread owns: a store of its share's markings (a part of the search's store, numbered in the order
/// it met them: lookups and expansions read only what this thread wrote), its states of the level, and the
/// level's new states of its share. Aligned so that no two parts share a cache line.
struct alignas(128) LevelSearch::Part {
  explicit Part(StateSpace::Store& part) : store(part) {}

  StateSpace::Store& store;
  ReservedArray<StateId> number;     ///< per state of `store`: its state number (with_numbers; once numbered)
  std::vector<LevelState> frontier;  ///< the level's states to expand, in state order
  std::vector<LevelState> expanded;  ///< the level last expanded (for its arcs)
  Batch batches[3];
  std::vector<std::uint8_t> owners[3];  ///< per batch, per successor: its part
  // The level's new states: `store`'s states from `first_new` on, with the first firing met so far.
  std::uint64_t first_new = 0;
  ReservedArray<std::uint64_t> pending_key;
  ReservedArray<net::TransitionId> pending_fired;
  ReservedArray<char> in_later;
  std::size_t pending_room = 0;
  std::size_t made_here = 0;  ///< made in round 1 (from its own states: already in first-firing order)
  // The new states in first-firing order; `later` first holds those made, or given an earlier firing, in
  // round 2.
  ReservedArray<std::uint32_t> later;
  ReservedArray<std::uint32_t> order;
  ReservedArray<std::uint64_t> sorted_keys;
  ReservedArray<StateId> numbers;  ///< per rank in `order`: its state number
  std::size_t later_count = 0;
  std::size_t ordered = 0;        ///< new states in `order`
  std::size_t kept = 0;           ///< new states numbered (fewer when the limit cut the level)
  std::unique_ptr<Outbox[]> out;  ///< per part (its own unused)
  // With record_: per successor of its states, in order: the transitions and the reference.
  std::vector<net::TransitionId> log_fired;
  std::vector<std::uint32_t> log_also_end;
  std::vector<net::TransitionId> log_also;
  std::vector<std::uint64_t> log_ref;
  std::vector<std::size_t> log_source_end;  ///< per state expanded: its successors end here
  std::uint64_t arcs = 0;
  bool fits = true;
  bool with_fired = false;    ///< parents are kept: the first firing's transition too
  bool with_numbers = false;  ///< arcs are resolved: `number` is kept

  /// The level's new states so far.
  [[nodiscard]] std::size_t pending() const { return static_cast<std::size_t>(store.size() - first_new); }
  /// Records the first firing of the new state just stored.
  void add_pending(std::uint64_t key, net::TransitionId t) {
    const std::size_t p = pending() - 1;
    if (p >= pending_room) {
      pending_room = std::max<std::size_t>(4096, 2 * pending_room);
      pending_key.ensure(pending_room);
      if (with_fired) pending_fired.ensure(pending_room);
      in_later.ensure(pending_room);
      later.ensure(pending_room);
      order.ensure(pending_room);
      sorted_keys.ensure(pending_room);
      numbers.ensure(pending_room);
    }
    pending_key[p] = key;
    if (with_fired) pending_fired[p] = t;
    in_later[p] = 0;
  }
  /// Puts new state p into `later`.
  void put_later(std::uint32_t p) {
    in_later[p] = 1;
    later[later_count++] = p;
  }
};

LevelSearch::LevelSearch(Crew& crew, StateSpace& out, LevelHooks hooks, bool keep_graph, bool keep_parents)
    : crew_(crew),
      out_(out),
      hooks_(std::move(hooks)),
      keep_graph_(keep_graph),
      parents_(keep_parents),
      record_(keep_graph || hooks_.told),
      initial_(out.store_->at(0), out.store_->at(0) + out.store_->stride()) {
  const std::size_t n = crew.threads();
  for (std::size_t t = 0; t < n; ++t) {
    parts_.push_back(std::make_unique<Part>(out_.store_->add_part()));
    parts_.back()->out = std::make_unique<Outbox[]>(n);
    parts_.back()->with_fired = parents_;
    parts_.back()->with_numbers = record_;
    for (std::size_t u = 0; u < n; ++u) {
      parts_.back()->out[u].with_fired = parents_;
      parts_.back()->out[u].with_reply = record_;
    }
  }
}

LevelSearch::~LevelSearch() = default;

[[gnu::always_inline]] inline std::uint64_t LevelSearch::look_up(Part& part, const std::uint8_t* bytes,
                                                                 std::uint64_t h, std::uint64_t key,
                                                                 net::TransitionId fired, bool later) {
  const auto [state, inserted] = part.store.find_or_insert(bytes, h, true);
  if (state == UINT32_MAX) throw std::bad_alloc{};  // 32-bit numbers in one part's store: no room left
  if (inserted) {
    part.add_pending(key, fired);
    if (later) part.put_later(static_cast<std::uint32_t>(state - part.first_new));
    return state;
  }
  if (later && state >= part.first_new) {
    const auto p = static_cast<std::uint32_t>(state - part.first_new);
    if (key < part.pending_key[p]) {
      part.pending_key[p] = key;
      if (part.with_fired) part.pending_fired[p] = fired;
      if (part.in_later[p] == 0) part.put_later(p);
    }
  }
  return state;
}

void LevelSearch::expand_part(std::size_t t) {
  Part& part = *parts_[t];
  StateSpace::Store& own = part.store;
  const std::size_t stride = own.stride();
  const std::size_t n = parts_.size();
  for (std::size_t u = 0; u < n; ++u) part.out[u].clear();
  part.first_new = own.size();
  part.later_count = 0;
  part.log_fired.clear();
  part.log_also_end.clear();
  part.log_also.clear();
  part.log_ref.clear();
  part.log_source_end.clear();
  part.arcs = 0;
  part.fits = true;
  part.expanded.swap(part.frontier);
  part.frontier.clear();
  const std::vector<LevelState>& states = part.expanded;
  const std::size_t count = states.size();
  if (count == 0) {
    part.made_here = 0;
    return;
  }
  // Each successor's part, found once (the slots of this part's successors are prefetched as they are made).
  const auto find_owners = [&](const Batch& b, std::vector<std::uint8_t>& owners) {
    if (owners.size() < b.count) owners.resize(std::max(b.count, 2 * owners.size()));
    for (std::size_t k = 0; k < b.count; ++k) owners[k] = static_cast<std::uint8_t>(owner_of(b.hashes[k], n));
  };
  const Share share{&own, t, n};
  // Three stages: a state's successors are made and their slots prefetched two states before they are looked
  // up, and the markings the slots point at one state before (with two, the slot was seldom in the cache
  // yet).
  std::size_t now = 0;
  std::size_t next = 1;
  std::size_t ahead = 2;
  const auto make = [&](std::size_t i, std::size_t stage) {
    Batch& b = part.batches[stage];
    b.clear();
    if (i >= count) return;
    if (i + MARKING_AHEAD < count) __builtin_prefetch(own.at(states[i + MARKING_AHEAD].local));
    part.fits = hooks_.expand(own.at(states[i].local), b, share) && part.fits;
    find_owners(b, part.owners[stage]);
  };
  const auto prefetch_markings = [&](std::size_t stage) {
    const Batch& b = part.batches[stage];
    const std::uint8_t* owners = part.owners[stage].data();
    for (std::size_t k = 0; k < b.count; ++k) {
      if (owners[k] == t) own.prefetch_marking(b.hashes[k]);
    }
  };
  for (std::size_t i = 0; i < std::min(MARKING_AHEAD, count); ++i)
    __builtin_prefetch(own.at(states[i].local));
  make(0, now);
  make(1, next);
  prefetch_markings(now);
  for (std::size_t i = 0; i < count && part.fits; ++i) {
    const StateId s = states[i].number;
    make(i + 2, ahead);
    prefetch_markings(next);
    const Batch& b = part.batches[now];
    const std::uint8_t* owners = part.owners[now].data();
    for (std::size_t k = 0; k < b.count; ++k) {
      const std::uint8_t* bytes = b.bytes.data() + k * stride;
      const std::uint64_t h = b.hashes[k];
      const std::size_t o = owners[k];
      const std::uint64_t key = key_of(s, k);
      std::uint64_t ref = 0;
      if (o == t) {
        ref = look_up(part, bytes, h, key, b.fired[k], false);
      } else {
        ref = sent_ref(o, part.out[o].add(bytes, stride, h, key, b.fired[k]));
      }
      if (record_) {
        const auto also = b.also_of(k);
        part.log_fired.push_back(b.fired[k]);
        part.log_also.insert(part.log_also.end(), also.begin(), also.end());
        part.log_also_end.push_back(static_cast<std::uint32_t>(part.log_also.size()));
        part.log_ref.push_back(ref);
      }
    }
    part.arcs += b.count + b.also_count;
    if (record_) part.log_source_end.push_back(part.log_ref.size());
    const std::size_t done = now;
    now = next;
    next = ahead;
    ahead = done;
    if ((i & 1023U) == 1023U) {
      if (stop_.load(std::memory_order_relaxed) != 0) break;
      const StopReason r = hooks_.stop_now(t == 0 && (i & 0xFFFFU) == 0xFFFFU);
      if (r != StopReason::NONE) {
        stop_.store(static_cast<int>(r), std::memory_order_relaxed);
        break;
      }
    }
  }
  part.made_here = part.pending();
}

void LevelSearch::receive_part(std::size_t t) {
  Part& part = *parts_[t];
  StateSpace::Store& own = part.store;
  const std::size_t stride = own.stride();
  for (std::size_t u = 0; u < parts_.size(); ++u) {
    if (u == t) continue;
    Outbox& box = parts_[u]->out[t];
    const std::size_t count = box.count;
    for (std::size_t k = 0; k < std::min(2 * AHEAD, count); ++k) prefetch_slot(own, box.hashes[k]);
    for (std::size_t k = 0; k < std::min(AHEAD, count); ++k) own.prefetch_marking(box.hashes[k]);
    for (std::size_t k = 0; k < count; ++k) {
      if (k + 2 * AHEAD < count) prefetch_slot(own, box.hashes[k + 2 * AHEAD]);
      if (k + AHEAD < count) own.prefetch_marking(box.hashes[k + AHEAD]);
      const auto state = static_cast<StateId>(look_up(part, &box.bytes[k * stride], box.hashes[k],
                                                      box.keys[k], box.with_fired ? box.fired[k] : 0, true));
      if (box.with_reply) box.reply[k] = state;
    }
  }
  // The new states in first-firing order: those made from its own states keep theirs unless one sent was
  // earlier, and are in order; those made or lowered by what was sent are in order when one part sent them
  // (sent in first-firing order), else sorted.
  const auto by_key = [&](std::uint32_t a, std::uint32_t b) {
    return part.pending_key[a] < part.pending_key[b];
  };
  std::uint32_t* const later = part.later.data();
  const std::size_t later_count = part.later_count;
  if (!std::is_sorted(later, later + later_count, by_key)) std::sort(later, later + later_count, by_key);
  std::size_t ordered = 0;
  std::size_t j = 0;
  for (std::uint32_t p = 0; p < part.made_here; ++p) {
    if (part.in_later[p] != 0) continue;
    while (j < later_count && part.pending_key[later[j]] < part.pending_key[p])
      part.order[ordered++] = later[j++];
    part.order[ordered++] = p;
  }
  while (j < later_count) part.order[ordered++] = later[j++];
  part.ordered = ordered;
  for (std::size_t i = 0; i < ordered; ++i) part.sorted_keys[i] = part.pending_key[part.order[i]];
}

std::uint64_t LevelSearch::ranks_up_to(std::uint64_t key) const {
  std::uint64_t r = 0;
  for (const auto& part : parts_) {
    const std::uint64_t* keys = part->sorted_keys.data();
    r += static_cast<std::uint64_t>(std::upper_bound(keys, keys + part->ordered, key) - keys);
  }
  return r;
}

std::uint64_t LevelSearch::key_of_rank(std::uint64_t r) const {
  // The least key with more than r new states at or below it (keys are distinct: each is one firing).
  std::uint64_t lo = 0;
  std::uint64_t hi = UINT64_MAX;
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (ranks_up_to(mid) > r) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

void LevelSearch::number_part(std::uint64_t first, std::uint64_t last) {
  if (first >= last) return;
  StateSpace::Store& store = *out_.store_;
  const std::size_t n = parts_.size();
  // Where rank `first` falls in each part's order.
  const std::uint64_t from = key_of_rank(first);
  std::vector<std::size_t> at(n);
  for (std::size_t u = 0; u < n; ++u) {
    const std::uint64_t* keys = parts_[u]->sorted_keys.data();
    at[u] = static_cast<std::size_t>(std::lower_bound(keys, keys + parts_[u]->ordered, from) - keys);
  }
  for (std::uint64_t r = first; r < last; ++r) {
    std::size_t best = n;
    std::uint64_t best_key = 0;
    for (std::size_t u = 0; u < n; ++u) {
      const Part& part = *parts_[u];
      if (at[u] < part.ordered && (best == n || part.sorted_keys[at[u]] < best_key)) {
        best = u;
        best_key = part.sorted_keys[at[u]];
      }
    }
    Part& part = *parts_[best];
    const std::size_t i = at[best]++;
    const std::uint32_t p = part.order[i];
    const auto id = static_cast<StateId>(level_end_ + r);
    part.numbers[i] = id;
    store.place(id, best, static_cast<StateId>(part.first_new + p));
    if (parents_) {
      out_.parent_[id] = static_cast<StateId>(best_key >> 32);
      out_.parent_transition_[id] = part.pending_fired[p];
    }
  }
}

void LevelSearch::settle_part(std::size_t t) {
  Part& part = *parts_[t];
  if (part.with_numbers) part.number.ensure(part.store.size());
  part.frontier.resize(part.kept);
  for (std::size_t i = 0; i < part.kept; ++i) {
    const auto local = static_cast<StateId>(part.first_new + part.order[i]);
    if (part.with_numbers) part.number[local] = part.numbers[i];
    part.frontier[i] = {local, part.numbers[i]};
  }
}

StateId LevelSearch::resolve(std::size_t t, std::uint64_t ref) const {
  std::size_t owner = t;
  if ((ref & SENT) != 0) {
    owner = (ref >> 48) & 0x7FFFU;
    ref = parts_[t]->out[owner].reply[ref & 0xFFFFFFFFFFFFULL];
  }
  return parts_[owner]->number[ref];
}

void LevelSearch::each_part(bool small, const std::function<void(std::size_t)>& job) {
  // A part that runs out of memory stops the search (what is stored so far is still the answer), as the
  // serial search does; on the crew's threads the exception would end the process.
  const std::function<void(std::size_t)> guarded = [&](std::size_t t) {
    try {
      job(t);
    } catch (const std::bad_alloc&) {
      stop_.store(static_cast<int>(StopReason::MAX_MEMORY));
    }
  };
  if (small) {
    for (std::size_t t = 0; t < parts_.size(); ++t) guarded(t);
  } else {
    crew_.run_each(guarded);
  }
}

std::size_t LevelSearch::part_of(StateId g, std::vector<std::size_t>& at) const {
  for (std::size_t u = 0; u < parts_.size(); ++u) {
    const Part& part = *parts_[u];
    if (at[u] < part.expanded.size() && part.expanded[at[u]].number == g) return u;
  }
  return parts_.size();  // not reached: the parts' levels hold every state of the level
}

std::uint64_t LevelSearch::arcs_before(std::uint64_t level_begin, std::uint64_t level_end,
                                       std::uint64_t cut_key) {
  std::uint64_t arcs = 0;
  Batch& batch = parts_[0]->batches[0];
  for (std::uint64_t g = level_begin; g < level_end; ++g) {
    batch.clear();
    hooks_.expand(out_.store_->at(static_cast<StateId>(g)), batch, Share{nullptr, 0, parts_.size()});
    for (std::size_t k = 0; k < batch.count; ++k) {
      if (key_of(static_cast<StateId>(g), k) >= cut_key) return arcs;
      arcs += 1 + batch.also_of(k).size();
    }
  }
  return arcs;
}

bool LevelSearch::record_level(std::uint64_t level_begin, std::uint64_t level_end, std::uint64_t cut_key) {
  StateSpace::Store& store = *out_.store_;
  std::vector<std::size_t> at(parts_.size(), 0);
  for (std::uint64_t g = level_begin; g < level_end; ++g) {
    const auto s = static_cast<StateId>(g);
    const std::size_t t = part_of(s, at);
    const Part& part = *parts_[t];
    const std::size_t i = at[t]++;
    const std::size_t e0 = i == 0 ? 0 : part.log_source_end[i - 1];
    const std::size_t e1 = part.log_source_end[i];
    if (keep_graph_) out_.edge_begin_.push_back(out_.edges_);
    enabled_.clear();
    for (std::size_t e = e0; e < e1; ++e) {
      if (key_of(s, e - e0) == cut_key) {
        out_.stop_ = store.size() >= StateSpace::Store::MAX_STATES ? StopReason::STATE_NUMBERS
                                                                   : StopReason::MAX_STATES;
        return false;
      }
      const std::uint32_t a0 = e == 0 ? 0 : part.log_also_end[e - 1];
      const std::uint32_t a1 = part.log_also_end[e];
      out_.edges_ += 1 + (a1 - a0);
      enabled_.push_back(part.log_fired[e]);
      enabled_.insert(enabled_.end(), part.log_also.begin() + a0, part.log_also.begin() + a1);
      if (keep_graph_) {
        const StateId target = resolve(t, part.log_ref[e]);
        out_.edge_target_.push_back(target);
        out_.edge_transition_.push_back(part.log_fired[e]);
        for (std::uint32_t a = a0; a < a1; ++a) {
          out_.edge_target_.push_back(target);
          out_.edge_transition_.push_back(part.log_also[a]);
        }
      }
    }
    if (hooks_.told && !hooks_.told(s, enabled_)) {
      // Answered here: the states one thread would have stored by now are those first fired from here or
      // before.
      const std::uint64_t states =
          std::min<std::uint64_t>(store.size(), level_end_ + ranks_up_to(key_of(s, 0xFFFFFFFFU)));
      store.truncate(states);
      if (parents_) {
        out_.parent_.resize(states);
        out_.parent_transition_.resize(states);
      }
      if (g + 1 < states) out_.stop_ = StopReason::ANSWERED;
      return false;
    }
  }
  return true;
}

LevelSearch::Result LevelSearch::run(std::uint64_t limit) {
  StateSpace::Store& store = *out_.store_;
  const std::size_t n = parts_.size();
  {
    // The initial state, stored before the search began, becomes its owner's first; from here on the store's
    // markings are its parts'.
    const std::uint64_t h = store.hash(initial_.data());
    const std::size_t owner = owner_of(h, n);
    Part& part = *parts_[owner];
    part.store.find_or_insert(initial_.data(), h, true);
    store.commit(0);
    store.reserve(1);
    store.place(0, owner, 0);
    store.commit(1);
    if (part.with_numbers) {
      part.number.ensure(1);
      part.number[0] = 0;
    }
    part.frontier.push_back({0, 0});
  }
  const std::function<void(std::size_t)> expand = [this](std::size_t t) { expand_part(t); };
  const std::function<void(std::size_t)> receive = [this](std::size_t t) { receive_part(t); };
  const std::function<void(std::size_t)> settle = [this](std::size_t t) { settle_part(t); };
  std::uint64_t level_begin = 0;
  level_end_ = store.size();
  while (level_begin < level_end_) {
    const bool small = level_end_ - level_begin < SMALL_LEVEL;
    // A stop in rounds 1 and 2 leaves this level's states stored but unexpanded.
    const auto stopped = [&] {
      const int r = stop_.load();
      if (r != 0) out_.stop_ = static_cast<StopReason>(r);
      return r != 0;
    };
    each_part(small, expand);
    for (const auto& part : parts_) {
      if (!part->fits) return Result::NOT_ONE_SAFE;
    }
    if (stopped()) break;
    each_part(small, receive);
    if (stopped()) break;
    std::uint64_t fresh = 0;
    for (const auto& part : parts_) fresh += part->ordered;
    // Past the limit, one thread stops at the first firing of the first state it may not store.
    const std::uint64_t kept = std::min(fresh, limit - std::min(limit, level_end_));
    const std::uint64_t cut_key = kept < fresh ? key_of_rank(kept) : UINT64_MAX;
    for (const auto& part : parts_) {
      const std::uint64_t* keys = part->sorted_keys.data();
      part->kept = static_cast<std::size_t>(std::lower_bound(keys, keys + part->ordered, cut_key) - keys);
    }
    store.reserve(kept);
    if (parents_) {
      out_.parent_.resize(level_end_ + kept);
      out_.parent_transition_.resize(level_end_ + kept);
    }
    each_part(small || kept < SMALL_LEVEL,
              [&](std::size_t w) { number_part(kept * w / n, kept * (w + 1) / n); });
    store.commit(level_end_ + kept);
    each_part(small || kept < SMALL_LEVEL, settle);
    if (stopped()) break;
    if (record_) {
      if (!record_level(level_begin, level_end_, cut_key)) break;
    } else if (kept < fresh) {
      out_.edges_ += arcs_before(level_begin, level_end_, cut_key);
    } else {
      for (const auto& part : parts_) out_.edges_ += part->arcs;
    }
    if (kept < fresh) {
      out_.stop_ =
          store.size() >= StateSpace::Store::MAX_STATES ? StopReason::STATE_NUMBERS : StopReason::MAX_STATES;
      break;
    }
    level_begin = level_end_;
    level_end_ += kept;
    if (hooks_.progress) hooks_.progress();
    // The memory as often as the serial search reads it (every 64 Ki states: it reads /proc).
    if (const StopReason r = hooks_.stop_now((level_begin >> 16) != (level_end_ >> 16));
        r != StopReason::NONE) {
      out_.stop_ = r;
      break;
    }
  }
  return Result::EXPLORED;
}

}  // namespace cellnet::analysis::state_space
