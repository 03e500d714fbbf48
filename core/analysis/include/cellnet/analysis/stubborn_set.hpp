// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Stubborn sets (issue 18 item 3): partial-order reduction of a place/transition net's state space. In
/// each marking only the enabled transitions of a stubborn set are fired; the reduced space keeps every dead
/// marking and every marking that satisfies a goal condition reachable (Valmari's rules for deadlocks, with the
/// "interesting transitions" of a goal for reachability, as in TAPAAL and LoLA).

#include <cstdint>
#include <span>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/condition.hpp"

namespace cellnet::analysis {

/// A condition whose reachability the reduction must keep: `condition`, or its negation when `negated` (the
/// counterexample of an `always`).
struct Goal {
  const net::Condition* condition = nullptr;
  bool negated = false;
};

/// Computes stubborn sets of one net. @note Not thread-safe: one per exploring thread (it keeps scratch space).
class StubbornSets {
 public:
  /// True once the sets were found to keep nearly every successor (then each marking fires all it enables:
  /// still sound, without the sets' cost); the reduced space is then about the full one.
  [[nodiscard]] bool given_up() const { return given_up_; }
  /// Members closed so far over all markings (each costs a pass over its places' transitions): the sets' work.
  [[nodiscard]] std::uint64_t steps() const { return steps_; }

  /// Whether the rules hold for the net: pt semantics (no capacity blocks a firing) and no place gates (whose
  /// inhibitive form is an inhibitor arc).
  static bool applies_to(const net::CompiledNet& net);

  explicit StubbornSets(const net::CompiledNet& net);

  /// Sets `fire[t]` (sized to the transitions, all false on return except these) for the enabled transitions of
  /// a stubborn set of `marking`: one that keeps every dead marking when `deadlocks`, and the reachability of
  /// each goal. `enabled` lists the transitions enabled in `marking`. Fewer enabled transitions marked is a
  /// smaller reduced space; none marked means no goal is reachable from here and, with `deadlocks`, that the
  /// marking is dead.
  void choose(const std::uint32_t* marking, std::span<const net::TransitionId> enabled, std::span<const Goal> goals,
              bool deadlocks, std::vector<char>& fire);

 private:
  /// Adds the transitions any path from `marking` to one where the goal holds must fire one of (nothing when it
  /// holds already: then the marking itself is the one looked for).
  void interesting(const net::Condition& c, bool negated, const std::uint32_t* marking);
  void add(net::TransitionId t);
  void add_changing(const net::TokenSum& sum, bool raise);
  void add_enabling(net::TransitionId t, const std::uint32_t* marking);
  void add_disabling(net::TransitionId t);
  /// Closes the set under the rules: an enabled member brings every transition it can disable or be disabled by,
  /// a disabled one the producers of a place that holds it back. Stops, false, once `cap` enabled transitions are
  /// members (the set is then no better than one already known, or than firing everything).
  bool close(const std::uint32_t* marking, std::size_t cap);
  [[nodiscard]] bool is_enabled(net::TransitionId t) const { return enabled_mark_[t] == enabled_stamp_; }
  /// Into seeds_: the enabled transitions a deadlock-only set starts from, those of the fewest conflicts first
  /// (a small first set lets the later closures stop early).
  void pick_seeds(std::span<const net::TransitionId> enabled);
  /// Starts an empty set.
  void start();

  /// Counts what the sets keep, and gives up after TRIAL_STATES markings when they keep nine in ten.
  void weigh(std::size_t enabled, std::size_t fired);

  /// Markings after which the sets' worth is judged.
  static constexpr std::uint64_t TRIAL_STATES = 4096;
  /// Seeds tried for a set that only keeps deadlocks.
  static constexpr std::size_t MAX_SEEDS = 4;

  const net::CompiledNet& net_;
  std::vector<std::vector<net::TransitionId>> producers_;  // per place: transitions that put tokens on it
  std::vector<std::vector<net::TransitionId>> users_;      // per place: transitions that consume or read it
  std::vector<std::uint32_t> member_;                      // == stamp_: in the set being built
  std::vector<std::uint32_t> enabled_mark_;                // == stamp_: enabled in the marking at hand
  std::vector<net::TransitionId> work_;
  std::vector<net::TransitionId> members_;
  std::vector<net::TransitionId> best_;
  std::vector<net::TransitionId> seeds_;
  std::vector<std::size_t> cluster_;  // per transition: the transitions its firing conflicts with, statically
  std::size_t enabled_members_ = 0;  // enabled transitions in members_
  std::uint64_t steps_ = 0;          // members closed, over all markings: the sets' work
  std::uint32_t stamp_ = 0;
  std::uint32_t enabled_stamp_ = 0;
  std::uint64_t chosen_ = 0;
  std::uint64_t enabled_seen_ = 0;
  std::uint64_t fired_seen_ = 0;
  bool given_up_ = false;
};

}  // namespace cellnet::analysis
