// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Whether a composition of per-controller nets behaves like the original (paper section 3).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// Whether a composition behaves like the original, on the places they share. A marking of the
/// composition is quiescent when no place the decomposition added (an auxiliary place) is marked, that
/// is, no handshake is under way. Equivalent means: the quiescent markings, projected on the shared
/// places, are exactly the original's reachable markings, projected the same way, and from every reachable
/// marking of the composition a quiescent one can be reached (no handshake can get stuck).
struct EquivalenceReport {
  std::optional<bool> equivalent;  ///< null when either search was partial
  bool partial = false;            ///< a search stopped early (partial_reason says why)
  StopReason partial_reason = StopReason::NONE;
  std::uint64_t original_states = 0;
  std::uint64_t composed_states = 0;
  std::uint64_t quiescent_states = 0;
  bool reduced = false;  ///< the composition's space was the reduced one of quiescence_search.hpp (composed_states counts it)
  std::vector<std::string> auxiliary;       ///< places of the composition the original lacks
  std::vector<std::string> missing_places;  ///< places of the original the composition lacks (projected away)
  std::uint64_t missing_count = 0;          ///< original markings the composition never reaches
  std::vector<WitnessedMarking> missing;    ///< at most 10, with witnesses in the original
  std::uint64_t extra_count = 0;            ///< quiescent markings of the composition the original never reaches
  std::vector<WitnessedMarking> extra;      ///< at most 10, with witnesses in the composition
  std::uint64_t stuck_count = 0;            ///< composed markings from which no quiescent one is reachable
  std::vector<WitnessedMarking> stuck;      ///< at most 10, with witnesses in the composition
};

/// Told where a check is: phase "original" or "composed" (exploring that net; `states` found so far, 0 as the
/// phase begins, then about every hundred thousand) or "comparing" (`states`: the composition's).
/// @note Called on the checking thread; it should return quickly.
using EquivalenceProgress = std::function<void(std::string_view phase, std::uint64_t states)>;

/// What bounds an equivalence check, and how it searches the composition.
struct EquivalenceOptions {
  std::uint64_t max_states = 0;  ///< per search; 0: no limit
  std::size_t max_memory = 0;    ///< stop (partial) when the process's resident memory passes this; 0: none
  /// Stop (partial) once this time has passed.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Stop (partial) once this becomes true (a signal handler sets it). @note read on the checking thread.
  const std::atomic<bool>* interrupt = nullptr;
  /// The composition's space is the reduced one of quiescence_search.hpp (same answer, far fewer states: the
  /// handshakes of independent controllers are not interleaved), else its full reachability graph.
  bool reduced = true;
};

/// Explores both nets (free gates, as analyze does) and compares them; a search stopped by `options` leaves
/// `equivalent` null, with `partial` and its reason. @note Blocks until done; runs on the calling thread.
EquivalenceReport check_equivalence(const net::CompiledNet& original, const net::CompiledNet& composed,
                                    const EquivalenceOptions& options, const EquivalenceProgress& progress = {});

/// The report as one JSON object (keys as the struct's members).
std::string to_json(const EquivalenceReport& report);

/// The report for a person: a few lines.
std::string to_text(const EquivalenceReport& report);

}  // namespace cellnet::analysis
