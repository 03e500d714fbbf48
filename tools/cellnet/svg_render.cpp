// SPDX-License-Identifier: Apache-2.0
#include "svg_render.hpp"

#ifdef CELLNET_WITH_GRAPHVIZ
#include <graphviz/gvc.h>

#include <memory>
#endif

namespace cellnet::cli {

#ifdef CELLNET_WITH_GRAPHVIZ

bool svg_available() { return true; }

std::optional<std::string> render_svg(const std::string& dot, std::string& error) {
  // Each owner frees what it holds on every path out.
  const std::unique_ptr<GVC_t, int (*)(GVC_t*)> context(gvContext(), gvFreeContext);
  if (!context) {
    error = "Graphviz could not start (gvContext failed)";
    return std::nullopt;
  }
  const std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(agmemread(dot.c_str()), agclose);
  if (!graph) {
    error = "Graphviz could not read the net's DOT text";
    return std::nullopt;
  }
  if (gvLayout(context.get(), graph.get(), "dot") != 0) {
    error = "Graphviz could not lay the net out (its dot layout plugin is missing?)";
    return std::nullopt;
  }
  char* data = nullptr;
  unsigned int length = 0;
  const int rendered = gvRenderData(context.get(), graph.get(), "svg", &data, &length);
  std::optional<std::string> svg;
  if (rendered == 0 && data != nullptr) {
    svg.emplace(data, length);
  } else {
    error = "Graphviz could not draw SVG (its core plugin is missing?)";
  }
  if (data != nullptr) gvFreeRenderData(data);
  gvFreeLayout(context.get(), graph.get());
  return svg;
}

#else

bool svg_available() { return false; }

std::optional<std::string> render_svg(const std::string&, std::string& error) {
  error =
      "this cellnet was built without Graphviz's library (Debian libgraphviz-dev), so it cannot draw SVG: "
      "use --to dot and draw it with `dot -Tsvg`";
  return std::nullopt;
}

#endif

}  // namespace cellnet::cli
