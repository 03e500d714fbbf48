// SPDX-License-Identifier: Apache-2.0
// Breadth-first exploration over packed markings. The store is the queue: states are numbered in the order
// they are found and expanded in that order, so the numbering is the BFS order and parents give shortest paths.
//
// Speed comes from four things: (1) enabledness is tested only for the transitions "watched" by a marked
// place (each transition is watched by one of its input or read places, so an unmarked sentinel rules it out
// without looking at the others: watch.cpp), (2) transitions with the same inputs and outputs make one
// successor, looked up once, with an arc for each enabled member, (3) markings are fixed-size words on the stack,
// never heap vectors (marking_modes.hpp), and (4) a flat open-addressing table of 32-bit state numbers over
// packed markings on huge pages, whose lookups are prefetched one state ahead (store.hpp).
#include <algorithm>
#include <chrono>
#include <functional>
#include <new>
#include <span>
#include <tuple>
#include <type_traits>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/derived_signal.hpp"
#include "state_space/batch.hpp"
#include "state_space/crew.hpp"
#include "state_space/level_search.hpp"
#include "state_space/marking_modes.hpp"
#include "state_space/store.hpp"
#include "state_space/watch.hpp"

namespace cellnet::analysis {
namespace {

using state_space::Batch;
using state_space::BitMode;
using state_space::CHUNK_STATES;
using state_space::CountMode;
using state_space::Crew;
using state_space::NONE;
using state_space::Slice;

/// How a search ended: explored (completely or up to its limit), or given up because a firing put a second token
/// in a place of a bit-set store (the search must start again with counts).
enum class Outcome { EXPLORED, NOT_ONE_SAFE };

}  // namespace

/// The exploration loop, specialised for the marking representation.
template <typename Mode>
class Explorer {
 public:
  Explorer(const net::CompiledNet& net, const ExploreOptions& options, StateSpace& out)
      : net_(net), options_(options), out_(out), mode_(net) {}

  Outcome run() {
    out_.places_ = static_cast<std::uint32_t>(net_.place_count());
    out_.gate_blocked_ = state_space::blocked_by_gates(net_, net::fix_derived(net_, options_.fixed_gates));
    watch_ = state_space::make_watch(net_, out_.gate_blocked_);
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
    Outcome outcome = Outcome::EXPLORED;
    try {
      outcome = options_.threads > 1 ? run_parallel(limit, parents) : run_serial(limit, parents);
    } catch (const std::bad_alloc&) {
      // The system refused memory before --max-memory was reached: what is stored so far is still the answer.
      out_.stop_ = StopReason::MAX_MEMORY;
    }
    if (options_.keep_graph) {
      // Close the CSR; a state cut off by the limit keeps the arcs found so far.
      out_.edge_begin_.push_back(out_.edges_);
    }
    return outcome;
  }

 private:
  Outcome run_serial(std::uint64_t limit, bool parents) {
    StateSpace::Store& store = *out_.store_;
    std::uint64_t next_report = CHUNK_STATES;
    typename Mode::Marking cur{};
    typename Mode::Marking next{};
    // Successors of a state are made first and looked up afterwards, and those of the next state are made in
    // between, so the table lines and markings a lookup needs are prefetched well before it reads them. (A
    // third stage, making successors two states ahead, measured no faster.)
    Batch batches[2];
    Batch* now = &batches[0];
    Batch* ahead = &batches[1];
    bool ahead_ready = false;
    for (std::uint64_t s = 0; s < store.size(); ++s) {
      if (options_.keep_graph) out_.edge_begin_.push_back(out_.edges_);
      if (ahead_ready) {
        std::swap(now, ahead);  // the pointers: swapping the batches would move their vectors
      } else {
        now->clear();
        if (!successors(static_cast<StateId>(s), cur, next, *now)) return Outcome::NOT_ONE_SAFE;
      }
      for (std::size_t k = 0; k < now->count; ++k) store.prefetch_marking(now->hashes[k]);
      ahead_ready = s + 1 < store.size();
      if (ahead_ready) {
        ahead->clear();
        if (!successors(static_cast<StateId>(s + 1), cur, next, *ahead)) return Outcome::NOT_ONE_SAFE;
      }
      reduce(static_cast<StateId>(s), *now, 0, now->count);
      for (std::size_t k = 0; k < now->count; ++k) {
        if (!followed(*now, k)) continue;
        if (!file(static_cast<StateId>(s), *now, k, UINT32_MAX, limit, parents)) return Outcome::EXPLORED;
      }
      if (!expanded(static_cast<StateId>(s), *now, 0, now->count)) return Outcome::EXPLORED;
      report_progress(next_report);
    }
    return Outcome::EXPLORED;
  }

  /// Files successor k of `source` in `batch` (`known`: its state when a worker found it stored, else
  /// UINT32_MAX) and records its arcs; false when the search stops there: the limit is reached, or the new
  /// marking shows the net unbounded.
  bool file(StateId source, const Batch& batch, std::size_t k, StateId known, std::uint64_t limit, bool parents) {
    StateSpace::Store& store = *out_.store_;
    const std::uint8_t* bytes = batch.bytes.data() + k * store.stride();
    StateId target = known;
    bool inserted = false;
    if (target == UINT32_MAX) {
      std::tie(target, inserted) = store.find_or_insert(bytes, batch.hashes[k], store.size() < limit);
      if (target == UINT32_MAX) {
        out_.stop_ = store.size() >= StateSpace::Store::MAX_STATES ? StopReason::STATE_NUMBERS : StopReason::MAX_STATES;
        return false;
      }
    }
    return record(source, batch.fired[k], batch.also_of(k), target, inserted, bytes, parents);
  }

  /// Records the arc source -t-> target and those of the transitions `also` that make the same successor (and,
  /// for a new target, its parent: t); false when exploration must stop because the new marking shows the net
  /// unbounded.
  bool record(StateId source, net::TransitionId t, std::span<const net::TransitionId> also, StateId target,
              bool inserted, const std::uint8_t* bytes, bool parents) {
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

  /// After the successors of state s (entries [k0, k1) of `batch`) are all filed: tells on_expanded, and every
  /// 1024 states checks the interrupt and the time (the memory every 64 Ki states: it reads /proc); false when
  /// the search stops there.
  bool expanded(StateId s, const Batch& batch, std::size_t k0, std::size_t k1) {
    if (options_.on_expanded) {
      if (!options_.reduce) collect_enabled(batch, k0, k1);  // else reduce() collected them
      if (!options_.on_expanded(out_, s, enabled_)) {
        // Answered; unless nothing was left to explore anyway.
        if (std::uint64_t{s} + 1 < out_.store_->size()) out_.stop_ = StopReason::ANSWERED;
        return false;
      }
    }
    if ((s & 1023U) != 0) return true;
    return !must_stop((s & 0xFFFFU) == 0);
  }

  /// Whether the search must stop now: interrupted or past the deadline, or (when `memory`) past max_memory;
  /// sets the reason.
  bool must_stop(bool memory) {
    out_.stop_ = stop_now(memory);
    return out_.stop_ != StopReason::NONE;
  }

  /// Why the search must stop now (NONE: it goes on); as must_stop, but only reads. @note Safe from several
  /// threads at once.
  [[nodiscard]] StopReason stop_now(bool memory) const {
    if (options_.interrupt != nullptr && options_.interrupt->load(std::memory_order_relaxed)) {
      return StopReason::INTERRUPTED;
    }
    if (options_.deadline != std::chrono::steady_clock::time_point::max() &&
        std::chrono::steady_clock::now() >= options_.deadline) {
      return StopReason::TIME_LIMIT;
    }
    if (memory && options_.max_memory != 0 && resident_bytes() > options_.max_memory) return StopReason::MAX_MEMORY;
    return StopReason::NONE;
  }

  /// The transitions enabled in the state whose successors are entries [k0, k1) of `batch`, into enabled_.
  void collect_enabled(const Batch& batch, std::size_t k0, std::size_t k1) {
    enabled_.clear();
    for (std::size_t k = k0; k < k1; ++k) {
      enabled_.push_back(batch.fired[k]);
      for (const net::TransitionId u : batch.also_of(k)) enabled_.push_back(u);
    }
  }

  /// With a reduction: asks it which of state s's successors (entries [k0, k1) of `batch`) to follow.
  void reduce(StateId s, const Batch& batch, std::size_t k0, std::size_t k1) {
    if (!options_.reduce) return;
    collect_enabled(batch, k0, k1);
    out_.marking(s, reduce_marking_);
    options_.reduce(reduce_marking_.data(), enabled_, fire_);
  }

  /// Whether entry k of `batch` is followed: always without a reduction, else when one of the transitions that
  /// make it is to be fired.
  [[nodiscard]] bool followed(const Batch& batch, std::size_t k) const {
    if (!options_.reduce) return true;
    if (fire_[batch.fired[k]] != 0) return true;
    const auto also = batch.also_of(k);
    return std::any_of(also.begin(), also.end(), [&](net::TransitionId u) { return fire_[u] != 0; });
  }

  /// Calls the progress callback about every CHUNK_STATES states.
  void report_progress(std::uint64_t& next_report) const {
    const StateSpace::Store& store = *out_.store_;
    if (!options_.progress || store.size() < next_report) return;
    next_report = store.size() + CHUNK_STATES;
    options_.progress(store.size(), out_.edges_, store.bytes());
  }

  /// Appends the successors of state s to `out` (their table slots prefetched); false when one of them does not
  /// fit the marking mode (a second token in a place of a bit set). @note Only reads the store.
  bool successors(StateId s, typename Mode::Marking& cur, typename Mode::Marking& next, Batch& out) const {
    return successors_of(out_.store_->at(s), cur, next, out, out_.store_->prefetcher());
  }

  /// The same for a marking packed as the store packs it, with prefetch(h) called for each successor's hash as
  /// soon as it is made (spread out so, the prefetches seldom wait for a free line fill buffer).
  template <typename Prefetch>
  bool successors_of(const std::uint8_t* marking, typename Mode::Marking& cur, typename Mode::Marking& next,
                     Batch& out, const Prefetch& prefetch_slot) const {
    const StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    mode_.load(marking, cur);
    std::uint64_t cur_hash = 0;
    if constexpr (Mode::INCREMENTAL_HASH) cur_hash = store.hash(marking);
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
    bool fits = true;
    const auto kernel = mode_.kernel();
    // A copy the compiler keeps in registers: through the reference, every byte stored below could change it.
    const Prefetch prefetch = prefetch_slot;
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
        // An unfit successor is made and hashed like any other: the caller throws the whole batch away.
        fits = kernel.fire(t, c, n) && fits;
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
    return fits;
  }

  /// Expands states [first, last) into `out` without writing to the store, and finds which successors are stored.
  void expand_slice(std::uint64_t first, std::uint64_t last, Slice& out) noexcept {
    const StateSpace::Store& store = *out_.store_;
    const std::size_t stride = store.stride();
    Batch& batch = out.successors;
    batch.clear();
    out.known.clear();
    out.begin.clear();
    typename Mode::Marking cur{};
    typename Mode::Marking next{};
    // As in the serial search, the next state's successors are made between a state's prefetches and its lookups.
    out.fits = first >= last || successors(static_cast<StateId>(first), cur, next, batch);
    std::size_t from = 0;
    for (std::uint64_t s = first; s < last && out.fits; ++s) {
      const std::size_t to = batch.count;
      out.begin.push_back(static_cast<std::uint32_t>(from));
      for (std::size_t k = from; k < to; ++k) store.prefetch_marking(batch.hashes[k]);
      if (s + 1 < last) out.fits = successors(static_cast<StateId>(s + 1), cur, next, batch);
      for (std::size_t k = from; k < to; ++k) {
        out.known.push_back(store.find(batch.bytes.data() + k * stride, batch.hashes[k]));
      }
      from = to;
    }
    out.begin.push_back(static_cast<std::uint32_t>(batch.count));
  }

  /// Files what a worker made for states [first, last) in state order, exactly as the serial loop would; false
  /// when the search stops there.
  bool merge_slice(const Slice& slice, std::uint64_t first, std::uint64_t last, std::uint64_t limit, bool parents) {
    const StateSpace::Store& store = *out_.store_;
    const Batch& batch = slice.successors;
    for (std::uint64_t u = first; u < last; ++u) {
      const std::size_t i = u - first;
      if (options_.keep_graph) out_.edge_begin_.push_back(out_.edges_);
      const std::uint32_t k0 = slice.begin[i];
      const std::uint32_t k1 = slice.begin[i + 1];
      for (std::uint32_t k = k0; k < k1; ++k) {
        if (slice.known[k] == UINT32_MAX) store.prefetch(batch.hashes[k]);
      }
      reduce(static_cast<StateId>(u), batch, k0, k1);
      for (std::uint32_t k = k0; k < k1; ++k) {
        if (!followed(batch, k)) continue;
        if (!file(static_cast<StateId>(u), batch, k, slice.known[k], limit, parents)) return false;
      }
      if (!expanded(static_cast<StateId>(u), batch, k0, k1)) return false;
    }
    return true;
  }

  /// Several threads: where nothing decides state by state what is filed, the partitioned level search
  /// (LevelSearch); else blocks of consecutive states are expanded by all threads at once (the store is only
  /// read) and filed on this thread in state order (merge_slice). Either way the new successors are numbered
  /// exactly as the serial loop numbers them, so numbering, arcs and parents do not depend on the thread count.
  Outcome run_parallel(std::uint64_t limit, bool parents) {
    const unsigned n = options_.threads;
    Crew crew(n);
    // A reduction decides, state by state in state order, what is filed; a new count marking is checked for
    // unboundedness against its BFS path. Those merge on this thread.
    if (!options_.reduce && !Mode::NEEDS_PARENTS) {
      state_space::LevelHooks hooks;
      hooks.expand = [this](const std::uint8_t* marking, Batch& batch, const state_space::Share& share) {
        typename Mode::Marking cur{};
        typename Mode::Marking next{};
        if (share.own == nullptr) return successors_of(marking, cur, next, batch, [](std::uint64_t) {});
        return successors_of(marking, cur, next, batch, [own = share.own->prefetcher(), part = share.part,
                                                          parts = share.parts](std::uint64_t h) {
          if (state_space::owner_of(h, parts) == part) own(h);
        });
      };
      if (options_.on_expanded) {
        hooks.told = [this](StateId s, std::span<const net::TransitionId> enabled) {
          return options_.on_expanded(out_, s, enabled);
        };
      }
      hooks.stop_now = [this](bool memory) { return stop_now(memory); };
      std::uint64_t next_report = CHUNK_STATES;
      hooks.progress = [this, &next_report] { report_progress(next_report); };
      state_space::LevelSearch search(crew, out_, std::move(hooks), options_.keep_graph, parents);
      return search.run(limit) == state_space::LevelSearch::Result::EXPLORED ? Outcome::EXPLORED
                                                                           : Outcome::NOT_ONE_SAFE;
    }
    const StateSpace::Store& store = *out_.store_;
    // Blocks of this many states per thread, each cut into slices taken by whichever thread is free: on a busy
    // machine one thread may get no processor for a while, and the others then expand its slices.
    constexpr std::uint64_t PER_THREAD = 4096;
    constexpr std::size_t SLICES_PER_THREAD = 8;
    const std::size_t parts = std::size_t{n} * SLICES_PER_THREAD;
    std::vector<Slice> slices(parts);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges(parts);
    const std::function<void(std::size_t)> expand = [&](std::size_t v) {
      expand_slice(ranges[v].first, ranges[v].second, slices[v]);
    };
    std::uint64_t next_report = CHUNK_STATES;
    for (std::uint64_t s = 0; s < store.size();) {
      // A block no larger than what is already stored, so each slice gets a fair share.
      const std::uint64_t block = std::min<std::uint64_t>(store.size() - s, PER_THREAD * n);
      for (std::size_t v = 0; v < parts; ++v) ranges[v] = {s + block * v / parts, s + block * (v + 1) / parts};
      crew.run(parts, expand);
      for (const Slice& slice : slices) {
        if (!slice.fits) return Outcome::NOT_ONE_SAFE;
      }
      for (std::size_t v = 0; v < parts; ++v) {
        if (!merge_slice(slices[v], ranges[v].first, ranges[v].second, limit, parents)) return Outcome::EXPLORED;
      }
      s += block;
      report_progress(next_report);
    }
    return Outcome::EXPLORED;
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
  state_space::Watch watch_;
  std::vector<net::TransitionId> enabled_;  // the transitions enabled in the state just expanded, for on_expanded
  std::vector<std::uint32_t> reduce_marking_;  // the marking of the state being reduced
  std::vector<char> fire_;                     // per transition: followed in the state being reduced
};

namespace {

/// Explores with a bit-set store of `words` 64-bit words (fixed at compile time up to 4, the common case).
Outcome explore_bits(const net::CompiledNet& net, const ExploreOptions& options, StateSpace& out, std::size_t words) {
  switch (words) {
    case 1:
      return Explorer<BitMode<1>>(net, options, out).run();
    case 2:
      return Explorer<BitMode<2>>(net, options, out).run();
    case 3:
      return Explorer<BitMode<3>>(net, options, out).run();
    case 4:
      return Explorer<BitMode<4>>(net, options, out).run();
    default:
      return Explorer<BitMode<0>>(net, options, out).run();
  }
}

}  // namespace

StateSpace StateSpace::explore(const net::CompiledNet& net, const ExploreOptions& options) {
  const std::size_t words = std::max<std::size_t>((net.place_count() + 63) / 64, 1);
  if (state_space::bit_store_possible(net) && words <= state_space::MAX_WORDS) {
    StateSpace out;
    out.bit_store_ = true;
    if (explore_bits(net, options, out, words) == Outcome::EXPLORED) return out;
    // A second token in a place: start again with counts.
    if (options.on_restart) options.on_restart();
  }
  StateSpace out;
  out.bit_store_ = false;
  Explorer<CountMode>(net, options, out).run();
  return out;
}

}  // namespace cellnet::analysis
