// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file `analyze --compositional`: the net with its macro places kept as places (the abstract net) and each
/// subnet as a block, analysed apart, and what that says of the expanded net (paper section 4.1: "hierarchical
/// decomposition assures detailed net models free from deadlock").

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/refinement.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::analysis {

/// The conclusion for the expanded net, or why none is drawn. When every macro is a proper refinement, the
/// abstract net meets each block only at its entry and exit places (no `place:` gate reads inside a block,
/// arcs of weight 1, no read arc on a macro place) and no second token can enter a block while it runs, the
/// expanded net is safe, deadlock-free and live exactly when the abstract net is.
struct CompositionalReport {
  std::string refused;  ///< why no conclusion is drawn ("" when one is)
  std::uint64_t abstract_states = 0;
  std::uint64_t abstract_edges = 0;
  bool partial = false;                ///< the abstract net's search stopped early
  std::vector<RefinementCheck> blocks;  ///< every macro, nested ones too, with its own state count
  std::optional<bool> safe;
  std::optional<bool> deadlock;
  std::optional<bool> live;
  std::vector<Deadlock> deadlocks;  ///< dead markings of the abstract net, with witnesses there
};

/// Analyses `net` as read (read_net_file, validated, macros not expanded) with `blocks` from check_refinements
/// on it. `options` bounds the abstract net's search (its questions are set here).
CompositionalReport analyze_compositionally(const net::Net& net, std::vector<RefinementCheck> blocks,
                                            net::Semantics semantics, AnalysisOptions options);

/// The report as one JSON object: refused, abstract {states, edges, partial}, blocks {MACRO: states}, safe,
/// deadlock, live.
std::string to_json(const CompositionalReport& report);

/// The report for a person: a few lines.
std::string to_text(const CompositionalReport& report);

}  // namespace cellnet::analysis
