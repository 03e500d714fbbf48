#pragma once
/// @file Per-controller nets put back together: the index file that lists them, their composition into one
/// net, and the check that the composition reaches the same markings as the original (paper section 3).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/core/analysis.hpp"
#include "cellnet/core/compiled_net.hpp"
#include "cellnet/core/decomposition.hpp"
#include "cellnet/core/diagnostic.hpp"
#include "cellnet/core/net.hpp"

namespace cellnet::core {

/// File name of the index `cellnet export --split-by controller` writes into its output folder.
inline constexpr const char* COMPOSITION_INDEX = "composition.yaml";

/// One part of a composition: the controller it runs and its net file (relative to the index).
struct CompositionPart {
  std::string controller;
  std::string net;
};

/// The index YAML: `composition: NAME`, `original: FILE`, `parts: [{controller, net}]`, and the gate links.
/// `original` and each part's `net` are written relative to the index file's folder.
std::string to_composition_yaml(const std::string& name, const std::string& original,
                                const std::vector<CompositionPart>& parts, const std::vector<GateLink>& gates);

/// A composition read from its index: the composed net and, when the index names one, the original.
struct CompositionLoad {
  std::optional<Net> composed;
  std::optional<Net> original;
  std::vector<CompositionPart> parts;
  Diagnostics diagnostics;
  /// True when the composed net was made and no problem was found.
  [[nodiscard]] bool ok() const { return composed.has_value() && diagnostics.ok(); }
};

/// Reads an index file, or `DIR/composition.yaml` when `path` is a folder, loads every part and composes.
CompositionLoad load_composition(const std::string& path);

/// One net from per-controller parts: each part's own places (mirrors dropped: their owner holds them) and
/// every transition. Two parts defining one place or transition, or a mirror no part owns, is an error.
std::optional<Net> compose(const std::vector<Net>& parts, const std::vector<std::string>& controllers,
                           const std::string& name, Diagnostics& diagnostics);

/// Whether a composition behaves like the original, on the places they share. A marking of the
/// composition is quiescent when no place the decomposition added (an auxiliary place) is marked, that
/// is, no handshake is under way. Equivalent means: the quiescent markings, projected on the shared
/// places, are exactly the original's reachable markings, projected the same way, and from every reachable
/// marking of the composition a quiescent one can be reached (no handshake can get stuck).
struct EquivalenceReport {
  std::optional<bool> equivalent;  ///< null when either search was partial
  std::uint64_t original_states = 0;
  std::uint64_t composed_states = 0;
  std::uint64_t quiescent_states = 0;
  std::vector<std::string> auxiliary;       ///< places of the composition the original lacks
  std::vector<std::string> missing_places;  ///< places of the original the composition lacks (projected away)
  std::uint64_t missing_count = 0;          ///< original markings the composition never reaches
  std::vector<WitnessedMarking> missing;    ///< at most 10, with witnesses in the original
  std::uint64_t extra_count = 0;            ///< quiescent markings of the composition the original never reaches
  std::vector<WitnessedMarking> extra;      ///< at most 10, with witnesses in the composition
  std::uint64_t stuck_count = 0;            ///< composed markings from which no quiescent one is reachable
  std::vector<WitnessedMarking> stuck;      ///< at most 10, with witnesses in the composition
};

/// Explores both nets (free gates, as analyze does) and compares them; `max_states` bounds each search.
EquivalenceReport check_equivalence(const CompiledNet& original, const CompiledNet& composed,
                                    std::uint64_t max_states);

/// The report as one JSON object (keys as the struct's members).
std::string to_json(const EquivalenceReport& report);

/// The report for a person: a few lines.
std::string to_text(const EquivalenceReport& report);

}  // namespace cellnet::core
