// SPDX-License-Identifier: Apache-2.0
// `export --to svg`: Graphviz's library, loaded from libcellnet_svg_render.so when this build has it.
#include "svg_render.hpp"

#ifdef CELLNET_WITH_GRAPHVIZ
#include <cstdlib>

#include "cellnet/plugin_host/own_library.hpp"
#include "svg_render_library.h"
#endif

namespace cellnet::cli {

#ifdef CELLNET_WITH_GRAPHVIZ

bool svg_available() { return true; }

std::optional<std::string> render_svg(const std::string& dot, std::string& error) {
  // Graphviz is loaded only here (svg_render_library.h): no other command maps it.
  const auto entry = plugin::load_library_entry(CELLNET_SVG_RENDER_LIBRARY, CELLNET_SVG_RENDER_ENTRY_NAME,
                                                plugin::own_library_dirs(plugin::this_program()));
  if (entry.function == nullptr) {
    error = entry.error;
    return std::nullopt;
  }
  char* svg = nullptr;
  std::size_t length = 0;
  char* why = nullptr;
  const int rendered = reinterpret_cast<cellnet_render_svg_fn>(entry.function)(dot.c_str(), &svg, &length, &why);
  std::optional<std::string> out;
  if (rendered == 0 && svg != nullptr) {
    out.emplace(svg, length);
  } else {
    error = why != nullptr ? why : "Graphviz could not draw SVG";
  }
  std::free(svg);
  std::free(why);
  return out;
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
