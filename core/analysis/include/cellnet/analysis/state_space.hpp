// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Explicit state-space exploration of a compiled net: breadth-first, markings packed as bit sets
/// (1-safe nets) or token counts (k-bounded nets) in a compact open-addressing store.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

using StateId = std::uint32_t;

class StateSpace;
namespace state_space {
class LevelSearch;
}

/// Why a search stopped before it had seen the whole reachability graph (NONE: it did not).
/// UNBOUNDED is the analysis's own: the explorer reports it through StateSpace::unbounded().
enum class StopReason { NONE, MAX_STATES, MAX_MEMORY, TIME_LIMIT, INTERRUPTED, ANSWERED, STATE_NUMBERS, UNBOUNDED };

/// The reason as `analyze --json` writes it: "max-states", "max-memory", "time-limit", "interrupted", "answered",
/// "state-numbers", "unbounded" ("" for NONE).
const char* to_string(StopReason reason);

/// Resident memory of this process in bytes (0 when the system does not tell).
std::size_t resident_bytes();

/// What to explore and what to keep.
struct ExploreOptions {
  std::uint64_t max_states = 0;          ///< stop (partial) when this many states are stored; 0: no limit
  std::size_t max_memory = 0;            ///< stop (partial) when the process's resident memory passes this; 0: none
  /// Stop (partial) once this time has passed.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Stop (partial) once this becomes true (a signal handler sets it). @note read on the exploring thread.
  const std::atomic<bool>* interrupt = nullptr;
  /// Called once per state whose successors are all known, in state order, with the transitions enabled in
  /// it (free gates count as enabled); returning false stops the search (every question asked is answered).
  /// The state's marking can be read from the space. @note called on the exploring thread.
  std::function<bool(const StateSpace& space, StateId state, std::span<const net::TransitionId> enabled)> on_expanded;
  /// Called when the search starts over with token counts (a firing put a second token in a place of the
  /// bit-set store): what on_expanded saw so far is to be forgotten.
  std::function<void()> on_restart;
  /// Partial-order reduction: called for each state, before its successors are stored, with its marking and the
  /// transitions enabled in it; sets fire[t] for the transitions to follow (the successors of the others are left
  /// out, and so are their arcs). Unset: every successor is followed. on_expanded still sees every enabled
  /// transition. @note called on the exploring thread.
  std::function<void(const std::uint32_t* marking, std::span<const net::TransitionId> enabled, std::vector<char>& fire)>
      reduce;
  bool keep_graph = false;               ///< keep every arc (for SCCs, deadlocks, conflicts)
  bool keep_parents = false;             ///< keep the breadth-first tree (shortest witnesses)
  std::map<std::string, bool> fixed_gates;  ///< signal name -> value; every other gate is free (environment)
  /// Threads that expand and file states (1: the calling thread only). Any count gives the same numbering and arcs.
  unsigned threads = 1;
  /// Called about every 65,536 states with the states and arcs found so far. @note called on the exploring thread.
  std::function<void(std::uint64_t states, std::uint64_t edges, std::size_t bytes)> progress;
};

/// A place whose count grows without bound: the firing sequence to a marking and the one that pumps it.
struct UnboundedWitness {
  std::vector<net::PlaceId> places;           ///< the places the pump strictly increases
  std::vector<net::TransitionId> prefix;      ///< from the initial marking to the marking that is covered
  std::vector<net::TransitionId> pump;        ///< repeating it adds tokens each time
};

/// The reachability graph (or its prefix when partial).
class StateSpace {
 public:
  StateSpace();
  ~StateSpace();
  StateSpace(StateSpace&&) noexcept;
  StateSpace& operator=(StateSpace&&) noexcept;

  /// Explores the net from its initial marking. Chooses the bit-set store when the net is 1-safe under its
  /// semantics and falls back to counts when a firing would put a second token in a place.
  static StateSpace explore(const net::CompiledNet& net, const ExploreOptions& options);

  /// Number of distinct reachable markings stored.
  [[nodiscard]] std::uint64_t state_count() const;
  /// Number of arcs (firings) found from the expanded states.
  [[nodiscard]] std::uint64_t edge_count() const { return edges_; }
  /// True when the search stopped early (a limit, an interrupt, every question answered) or found the net unbounded.
  [[nodiscard]] bool partial() const { return stop_ != StopReason::NONE || unbounded_.has_value(); }
  /// True when max_states was reached.
  [[nodiscard]] bool hit_limit() const { return stop_ == StopReason::MAX_STATES; }
  /// Why the search stopped early (NONE when it did not, or when only unboundedness stopped it).
  [[nodiscard]] StopReason stop_reason() const { return stop_; }
  /// The pumping witness when a place was found unbounded.
  [[nodiscard]] const std::optional<UnboundedWitness>& unbounded() const { return unbounded_; }
  /// True when markings are stored as bit sets (every reachable marking is 1-safe).
  [[nodiscard]] bool bit_store() const { return bit_store_; }
  /// Bytes the state store holds (markings and hash table), for bytes-per-state.
  [[nodiscard]] std::size_t store_bytes() const;
  /// Token counts of one stored state.
  void marking(StateId state, std::vector<std::uint32_t>& out) const;
  /// Shortest firing sequence from the initial marking (needs keep_parents).
  [[nodiscard]] std::vector<net::TransitionId> witness(StateId state) const;
  /// The breadth-first tree behind the witnesses: state s (not 0) was first reached from parent(s) by firing
  /// parent_transition(s) (needs keep_parents).
  [[nodiscard]] StateId parent(StateId state) const { return parent_[state]; }
  [[nodiscard]] net::TransitionId parent_transition(StateId state) const { return parent_transition_[state]; }
  /// True when the transition never can fire because fixed gates contradict it.
  [[nodiscard]] bool gate_blocked(net::TransitionId t) const { return gate_blocked_[t]; }

  /// Arcs of state s are [edge_begin(s), edge_begin(s+1)) (needs keep_graph; only expanded states).
  [[nodiscard]] std::uint64_t edge_begin(StateId s) const { return edge_begin_[s]; }
  [[nodiscard]] StateId edge_target(std::uint64_t e) const { return edge_target_[e]; }
  [[nodiscard]] net::TransitionId edge_transition(std::uint64_t e) const { return edge_transition_[e]; }
  /// Number of states whose arcs are all known (all states unless partial).
  [[nodiscard]] std::uint64_t expanded_count() const { return edge_begin_.empty() ? 0 : edge_begin_.size() - 1; }

  class Store;

 private:
  template <typename Mode>
  friend class Explorer;
  friend class state_space::LevelSearch;

  std::unique_ptr<Store> store_;
  bool bit_store_ = true;
  StopReason stop_ = StopReason::NONE;
  std::uint64_t edges_ = 0;
  std::uint32_t places_ = 0;
  std::optional<UnboundedWitness> unbounded_;
  std::vector<bool> gate_blocked_;
  std::vector<std::uint64_t> edge_begin_;
  std::vector<StateId> edge_target_;
  std::vector<net::TransitionId> edge_transition_;
  std::vector<StateId> parent_;
  std::vector<net::TransitionId> parent_transition_;
};

}  // namespace cellnet::analysis
