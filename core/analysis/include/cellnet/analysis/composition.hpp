// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Per-controller nets put back together: the index file that lists them, their composition into one
/// net, and the check that the composition reaches the same markings as the original (paper section 3).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/analysis/decomposition.hpp"
#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::analysis {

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
  std::optional<net::Net> composed;
  std::optional<net::Net> original;
  std::vector<CompositionPart> parts;
  base::Diagnostics diagnostics;
  /// True when the composed net was made and no problem was found.
  [[nodiscard]] bool ok() const { return composed.has_value() && diagnostics.ok(); }
};

/// Reads an index file, or `DIR/composition.yaml` when `path` is a folder, loads every part and composes.
CompositionLoad load_composition(const std::string& path);

/// One net from per-controller parts: each part's own places (mirrors dropped: their owner holds them) and
/// every transition. Two parts defining one place or transition, or a mirror no part owns, is an error.
std::optional<net::Net> compose(const std::vector<net::Net>& parts, const std::vector<std::string>& controllers,
                           const std::string& name, base::Diagnostics& diagnostics);

}  // namespace cellnet::analysis
