#pragma once
/// @file Behavioural and structural analysis of a net (issue 3): reachability, deadlocks with witnesses,
/// liveness, reversibility, stable places, contact, conflicts, token-free loops and invariants.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/analysis/structural.hpp"

namespace cellnet::analysis {

/// What `cellnet analyze` is asked for.
struct AnalysisOptions {
  std::uint64_t max_states = 20'000'000;    ///< stop, and report partial, beyond this many states; 0: no limit
  std::map<std::string, bool> fixed_gates;  ///< `--gates FILE`: signals with a fixed value; all others are free
  unsigned threads = 1;                     ///< exploration threads (`--threads`); the answers do not depend on it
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

/// Everything `cellnet analyze` reports; an optional is null when the search was partial and the verdict
/// needs the whole graph.
struct AnalysisReport {
  std::string net;
  net::Semantics semantics = net::Semantics::PT;
  std::uint64_t states = 0;
  std::uint64_t edges = 0;
  bool partial = false;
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
