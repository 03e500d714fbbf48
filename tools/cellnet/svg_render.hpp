// SPDX-License-Identifier: Apache-2.0
#pragma once
// A DOT graph laid out and drawn as SVG by Graphviz's library (Debian libgraphviz-dev), when cellnet was built
// with it: `cellnet export --to svg`.

#include <optional>
#include <string>

namespace cellnet::cli {

/// True when this build can draw SVG (it found Graphviz's library when it was configured).
bool svg_available();

/// `dot` laid out with the dot engine and drawn as SVG; nullopt with `error` set (why, for the user) when this
/// build has no Graphviz or Graphviz refuses the graph.
/// @note Not thread-safe (Graphviz's context is process-wide); blocks for the layout.
std::optional<std::string> render_svg(const std::string& dot, std::string& error);

}  // namespace cellnet::cli
