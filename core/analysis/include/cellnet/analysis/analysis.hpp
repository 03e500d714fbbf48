// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Behavioural and structural analysis of a net (issue 3): reachability, deadlocks with witnesses,
/// liveness, reversibility, stable places, contact, conflicts, token-free loops and invariants.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/analysis/structural.hpp"
#include "cellnet/analysis/structural_reduction.hpp"

namespace cellnet::analysis {

/// The questions `cellnet analyze` answers, as bits: a search computes only what the asked ones need, and
/// stops once each is decided (only LIVE and REVERSIBLE keep the reachability graph).
namespace question {
inline constexpr std::uint32_t DEADLOCK = 1U << 0;
inline constexpr std::uint32_t SAFE = 1U << 1;        ///< and the token bounds
inline constexpr std::uint32_t LIVE = 1U << 2;
inline constexpr std::uint32_t QUASI_LIVE = 1U << 3;  ///< and the dead transitions
inline constexpr std::uint32_t REVERSIBLE = 1U << 4;
inline constexpr std::uint32_t STABLE = 1U << 5;
inline constexpr std::uint32_t CONTACT = 1U << 6;
inline constexpr std::uint32_t CONFLICTS = 1U << 7;
inline constexpr std::uint32_t PROPERTIES = 1U << 8;  ///< AnalysisOptions::properties and ::bounds
inline constexpr std::uint32_t STRUCTURE = 1U << 9;   ///< invariants, mutex proofs, token-free loops (no search)
inline constexpr std::uint32_t ALL = (1U << 10) - 1;
}  // namespace question

/// The bit of a question as `--only` names it (deadlock, safe, live, quasi-live, reversible, stable-marking,
/// contact, conflicts, properties, invariants); 0 when unknown.
std::uint32_t parse_question(const std::string& name);
/// Every name parse_question knows, for usage text and did-you-mean.
const std::vector<std::string>& question_names();

/// A sum of token counts whose greatest value over the reachable markings is asked (the contest's UpperBounds).
struct Bound {
  std::string name;
  net::TokenSum places;  ///< bound to the compiled net analysed
};

/// What `cellnet analyze` is asked for.
struct AnalysisOptions {
  std::uint32_t questions = question::ALL;  ///< what to answer (bits of `question`)
  /// Properties to decide (with question::PROPERTIES): from the net file, bound to the compiled net analysed.
  std::vector<net::Property> properties;
  /// Token sums to bound (with question::PROPERTIES).
  std::vector<Bound> bounds;
  std::uint64_t max_states = 20'000'000;    ///< stop, and report partial, beyond this many states; 0: no limit
  std::size_t max_memory = 0;               ///< stop, partial, when resident memory passes this many bytes; 0: none
  /// Stop, partial, at this time (`--time-limit`).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  const std::atomic<bool>* interrupt = nullptr;  ///< stop, partial, once true (SIGINT, SIGTERM)
  std::map<std::string, bool> fixed_gates;  ///< `--gates FILE`: signals with a fixed value; all others are free
  unsigned threads = 1;                     ///< exploration threads (`--threads`); the answers do not depend on it
  /// Stubborn-set reduction (`--por`) where it keeps the answers: only deadlocks and properties asked (no
  /// bounds), pt semantics, no place gates (README, "Partial-order reduction").
  bool partial_order = true;
  /// Structural reduction (`--reduce`) where it keeps the answers: only deadlocks asked, pt semantics, no gates
  /// (README, "Structural reduction").
  bool structural = true;
  bool invariants = true;                   ///< compute p- and t-invariants
  std::size_t max_invariants = 1000;        ///< stop listing invariants beyond this many
  /// Progress: states, arcs, bytes of the store. @note called on the analysing thread.
  std::function<void(std::uint64_t, std::uint64_t, std::size_t)> progress;
};

/// A reachable marking with the shortest firing sequence that reaches it.
struct WitnessedMarking {
  std::map<std::string, std::uint32_t> marking;  ///< marked places only
  std::vector<std::string> witness;              ///< transition ids from the initial marking
};

/// A dead marking and the gates (fixed by --gates) or blocked outputs it waits on.
struct Deadlock : WitnessedMarking {
  std::vector<std::string> waits_on;
};

/// A marking where the ce rule blocks a transition whose inputs are marked because an output is full.
struct Contact : WitnessedMarking {
  std::string transition;
  std::vector<std::string> full_places;
};

/// A place with several output transitions, and whether two of them are ever enabled together.
struct Conflict {
  std::string place;
  std::vector<std::string> transitions;
  std::optional<bool> behavioural;                 ///< null when the search was partial and found none
  std::vector<std::string> enabled_together;       ///< the two transitions, when behavioural
  std::optional<WitnessedMarking> witness;
};

/// Pumping witness of an unbounded place.
struct Unboundedness {
  std::vector<std::string> places;
  std::vector<std::string> prefix;
  std::vector<std::string> pump;
};

/// One property of the net file decided: whether it holds, and the shortest firing sequence to a marking that
/// breaks a `never`/`always` or reaches a `reachable` (null when the search was partial and found none).
struct PropertyResult {
  std::string name;
  net::PropertyKind kind = net::PropertyKind::NEVER;
  std::optional<bool> holds;
  std::optional<WitnessedMarking> witness;
};

/// The greatest value of a Bound: `value` once the whole space was seen, `at_least` the greatest seen so far.
struct BoundResult {
  std::string name;
  std::optional<std::uint64_t> value;
  std::uint64_t at_least = 0;
};

/// Everything `cellnet analyze` reports; an optional is null when the question was not asked, or the search
/// was partial and the verdict needs the whole graph.
struct AnalysisReport {
  std::string net;
  net::Semantics semantics = net::Semantics::PT;
  std::uint32_t questions = question::ALL;  ///< what was asked
  std::uint64_t states = 0;  ///< stored (of the reduced space when `reductions` says so)
  std::uint64_t edges = 0;
  std::vector<std::string> reductions;  ///< what reduced the search: "structural", "stubborn-sets"
  std::optional<StructuralRemoval> removed;  ///< what the structural reduction removed, when it applied
  bool partial = false;
  StopReason partial_reason = StopReason::NONE;  ///< why the search stopped before the whole graph
  std::vector<PropertyResult> properties;
  std::vector<BoundResult> bounds;
  std::optional<Unboundedness> unbounded;
  std::map<std::string, std::uint32_t> max_tokens_per_place;
  std::uint32_t max_tokens_per_marking = 0;
  std::optional<bool> safe;
  std::optional<bool> deadlock;
  std::uint64_t deadlock_count = 0;
  std::vector<Deadlock> deadlocks;
  std::optional<bool> live;
  std::optional<bool> quasi_live;
  std::optional<std::vector<std::string>> dead_transitions;
  std::optional<bool> reversible;
  std::optional<bool> stable_marking;
  std::optional<bool> contact_free;  ///< no contact situation (ce); null when partial and none found
  std::uint64_t contact_count = 0;
  std::vector<Contact> contact;
  std::vector<Conflict> conflicts;
  std::vector<std::vector<std::string>> token_free_loops;
  InvariantSet p_invariants;
  InvariantSet t_invariants;
  std::vector<MutexProof> mutex;
  std::size_t store_bytes = 0;
};

/// Analyses a compiled net (its `semantics` decides the firing rule). Gates are free unless fixed.
AnalysisReport analyze(const net::CompiledNet& net, const AnalysisOptions& options);

}  // namespace cellnet::analysis
