// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A composition's state space reduced for the equivalence check (issue 18 item 7): stubborn sets that
/// keep every quiescent marking (no auxiliary place marked, no handshake under way) and every marking from
/// which none can be reached, on any net the explorer reads (ce or pt, read arcs, capacities, place gates;
/// signals free, as analyze has them).
///
/// Why it is exact. In a marking with a handshake under way the set holds every consumer of one marked
/// auxiliary place (any way to quiescence fires one), an enabled member brings every transition it can disable
/// or be disabled by, and a disabled member the transitions that can lift one clause of eq. 1 that refuses it.
/// Then (Valmari) the first member on any firing sequence from the marking is enabled and can be moved to the
/// front, so every quiescent marking reachable in the full space stays reachable from every stored marking, by
/// induction on the length of the sequence; and a sequence to a marking that cannot finish either holds a member
/// (moved to the front, shorter) or commutes with an enabled member (same length, one step along the reduced
/// graph). Quiescent markings fire everything, and so does a marking whose chosen successors include one
/// already stored in its own breadth-first layer or an earlier one: every cycle of the reduced graph then holds
/// a fully expanded marking, where the sequence's first transition is followed, so the second induction ends. The reduced graph therefore has the same
/// quiescent markings as the full one and a marking that cannot finish exactly when the full one has.

#include <cstdint>
#include <functional>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// The reduced reachability graph of a composition, with its breadth-first tree (shortest reduced witnesses).
/// @note Built and read on one thread.
class QuiescenceSpace {
 public:
  /// Explores `net` from its initial marking; a marking is quiescent when no place of `auxiliary` is marked.
  /// Stops (partial) once `max_states` are stored (0: no limit). `progress(states)` is called about every
  /// hundred thousand states.
  static QuiescenceSpace explore(const net::CompiledNet& net, const std::vector<net::PlaceId>& auxiliary,
                                 std::uint64_t max_states, const std::function<void(std::uint64_t)>& progress = {});

  /// Markings stored.
  [[nodiscard]] std::uint64_t state_count() const { return parent_.size(); }
  /// True when max_states stopped the search.
  [[nodiscard]] bool partial() const { return partial_; }
  /// The token counts of a stored marking, indexed by place.
  void marking(StateId state, std::vector<std::uint32_t>& out) const;
  /// The firing sequence (of the composition itself) along the breadth-first tree to `state`.
  [[nodiscard]] std::vector<net::TransitionId> witness(StateId state) const;
  /// Arcs of the reduced graph leaving `state` are [edge_begin(state), edge_begin(state + 1)).
  [[nodiscard]] std::uint64_t edge_begin(StateId state) const { return edge_begin_[state]; }
  /// The marking an arc leads to.
  [[nodiscard]] StateId edge_target(std::uint64_t edge) const { return targets_[edge]; }
  /// Markings where every enabled transition was followed (quiescent ones, and those the cycle rule widened).
  [[nodiscard]] std::uint64_t fully_expanded() const { return fully_expanded_; }

 private:
  QuiescenceSpace() = default;
  [[nodiscard]] const std::uint32_t* tokens(StateId s) const { return tokens_.data() + std::size_t{s} * places_; }

  std::size_t places_ = 0;
  std::vector<std::uint32_t> tokens_;  // places_ counts per stored marking
  std::vector<StateId> parent_;
  std::vector<net::TransitionId> via_;
  std::vector<std::uint64_t> edge_begin_;
  std::vector<StateId> targets_;
  std::uint64_t fully_expanded_ = 0;
  bool partial_ = false;
};

}  // namespace cellnet::analysis
