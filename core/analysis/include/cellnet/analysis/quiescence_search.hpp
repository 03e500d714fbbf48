// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A composition's state space reduced for the equivalence check (issue 18 item 7): stubborn sets that
/// keep every quiescent marking (no auxiliary place marked, no handshake under way) and every marking from
/// which none can be reached, on any net the explorer reads (ce or pt, read arcs, capacities, place gates;
/// signals free, as analyze has them). The search itself is the main explorer's (StateSpace::explore, with its
/// packed store, limits and interrupt), told by QuiescenceSets which successors to follow.
///
/// Why it is exact. In a marking with a handshake under way the set holds every consumer of one marked
/// auxiliary place (any way to quiescence fires one), an enabled member brings every transition it can disable
/// or be disabled by, and a disabled member the transitions that can lift one clause of eq. 1 that refuses it.
/// Then (Valmari) a disabled member stays disabled along any sequence of non-members, so the first member on
/// any firing sequence from the marking is enabled there and can be moved to the front (same end marking), and
/// every enabled member stays enabled along, and commutes with, any sequence of non-members.
/// (a) Every quiescent marking q the full graph reaches from a stored marking s is stored and reduced-reachable
///     from s, by induction on the length of a full path: at a quiescent s everything is followed; else the path
///     must fire a consumer of the chosen auxiliary place, so it holds a member, whose move to the front is one
///     reduced arc followed by a shorter path to q. No cycle proviso is needed (the path shrinks at every step).
/// (b) So a stored marking that cannot reach a quiescent one in the reduced graph cannot in the full one either.
/// (c) Conversely, let every stored marking reach a quiescent one in the reduced graph, and let a full path lead
///     from a stored s to a marking m that cannot finish. If s is quiescent, or the path holds a member, one
///     reduced arc leads to a stored marking with a shorter path to m (as in (a)). Otherwise take the first
///     arc of a shortest reduced path from s to quiescence, an enabled member t: t commutes with the whole path,
///     so the successor has a path of the same length to m·t, which cannot finish either, and is one step nearer
///     quiescence. The pair (path length, reduced distance to quiescence) falls lexicographically at every step,
///     so a stored marking that cannot finish is reached: a contradiction.
/// Hence the reduced graph has the full one's quiescent markings, and a stored marking that cannot finish
/// exactly when the full graph has a reachable one (the answers `missing`, `extra`, `stuck` or not are exact;
/// `stuck_count` counts stored markings only).

#include <cstdint>
#include <span>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/enabling.hpp"

namespace cellnet::analysis {

/// The stubborn sets of the reduced search: static dependency tables and the closure that builds one set.
/// @note Not thread-safe: it keeps scratch space (the explorer calls its reduction on one thread).
class QuiescenceSets {
 public:
  /// A marking of `net` is quiescent when no place of `auxiliary` is marked.
  QuiescenceSets(const net::CompiledNet& net, std::vector<net::PlaceId> auxiliary);

  /// Sets fire[t] (resized to the transitions) for the successors to follow from `marking`: every enabled
  /// transition in a quiescent marking, else the enabled members of the smallest stubborn set found.
  void choose(const std::uint32_t* marking, std::span<const net::TransitionId> enabled, std::vector<char>& fire);

 private:
  void start();
  void add(net::TransitionId t);
  void add_all(const std::vector<net::TransitionId>& list);
  void add_conflicts(net::TransitionId t);
  void add_enablers(net::TransitionId t, const std::uint32_t* marking);
  [[nodiscard]] const std::vector<net::TransitionId>& lifters_of(const net::TransitionArcs& arcs, net::Clause clause,
                                                                 std::uint32_t i) const;
  std::size_t close(const std::uint32_t* marking);

  const net::CompiledNet& net_;
  std::vector<net::PlaceId> auxiliary_;
  std::vector<std::vector<net::TransitionId>> raisers_;     // per place: transitions that add tokens to it
  std::vector<std::vector<net::TransitionId>> lowerers_;    // per place: transitions that take tokens from it
  std::vector<std::vector<net::TransitionId>> wants_more_;  // per place: transitions more tokens there can enable
  std::vector<std::vector<net::TransitionId>> wants_less_;  // per place: transitions fewer tokens there can enable
  std::vector<std::uint32_t> member_;
  std::vector<net::TransitionId> members_;
  std::vector<net::TransitionId> best_;
  std::vector<char> enabled_mark_;  // per transition: enabled in the marking being reduced
  std::uint32_t stamp_ = 0;
};

/// The reduced reachability graph of `net` toward the markings with no place of `auxiliary` marked, explored
/// with `options` (its limits, interrupt and progress; keep_graph and keep_parents are set here, and reduce).
/// @note Blocks until the search ends; runs on the calling thread.
StateSpace explore_toward_quiescence(const net::CompiledNet& net, const std::vector<net::PlaceId>& auxiliary,
                                     ExploreOptions options);

}  // namespace cellnet::analysis
