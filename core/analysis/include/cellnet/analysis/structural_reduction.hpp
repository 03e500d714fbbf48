// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Structural reduction of a place/transition net before its state space is searched (issue 18 item 4):
/// rules that keep every reachable dead marking, applied to a copy, with the way back from the reduced net's
/// answers to the original's.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/analysis/implicit_places.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// What the rules removed from the original net.
struct StructuralRemoval {
  std::vector<std::string> dead_transitions;  ///< can never fire: an input place is never marked
  std::vector<std::string> places;            ///< post-agglomerated away (each with the transitions around it)
  std::vector<std::string> pre_agglomerated;  ///< pre-agglomerated away: its one consumer fused into each producer
  std::vector<ImplicitPlace> implicit_places;  ///< removed as implicit, with what gives their tokens back
  std::size_t transitions_before = 0;
  std::size_t transitions_after = 0;
};

/// A net reduced for the deadlock question, and how to read its answers on the original.
struct ReducedNet {
  std::shared_ptr<const net::CompiledNet> net;  ///< pt semantics; its places are a subset of the original's
  /// Per transition of `net`: the original transitions its firing stands for, in firing order.
  std::vector<std::vector<std::string>> fires;
  StructuralRemoval removed;

  /// The firing sequence of the original net that `witness` (transition ids of `net`) stands for.
  [[nodiscard]] std::vector<std::string> original_witness(const std::vector<std::string>& witness) const;
  /// Adds the implicit places' tokens to a marking of `net` (marked places only, the others empty).
  void complete_marking(std::map<std::string, std::uint32_t>& marking) const;
};

/// Whether the rules hold for the net: pt semantics and no gates at all (a gate may hold a transition back
/// whatever the marking, which the agglomeration rule does not allow for).
bool structural_reduction_applies(const net::CompiledNet& net);

/// Reduces `net` by four rules that keep its dead markings exactly (the reduced net's reachable dead markings are
/// the original's, with the removed places empty) and map each firing back to a firing sequence of the original:
///  - implicit places (implicit_places.hpp) are removed: the same firing sequences, so the same dead markings;
///  - dead transitions: one with an input or read place that no firing can ever mark is removed;
///  - post-agglomeration (Berthelot): an initially empty place p with one producer h (which neither takes nor
///    reads p, and puts one token on it) whose consumers f each take only p's one token and put none back is
///    removed; h and each f become one transition h.f;
///  - pre-agglomeration: an initially empty place p with one consumer f, which takes only p's one token and
///    puts none back, and producers H that each put one token on p and neither take nor read it, is removed;
///    f is fused into each h (h.f).
/// The agglomerations are applied until no place qualifies (after the implicit places and dead transitions).
/// Only deadlocks are kept: markings in which p holds a token are skipped, so a property over markings may
/// change. Returns nullopt when no rule applies. @note Pure: allocates the copy, no other effect.
std::optional<ReducedNet> reduce_for_deadlocks(const net::CompiledNet& net);

/// Removes the implicit places of `net` that are not `kept` (the places a property or bound reads) and nothing
/// else: the reduced net fires the same sequences (its transitions are the original's, by the same ids), so it
/// has the same reachability graph, and every condition over kept places and enabling has the same answer.
/// Returns nullopt when no place goes. @note Pure.
std::optional<ReducedNet> reduce_implicit_places(const net::CompiledNet& net, const std::vector<bool>& kept);

}  // namespace cellnet::analysis
