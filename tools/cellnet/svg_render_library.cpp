// SPDX-License-Identifier: Apache-2.0
// Graphviz's layout and SVG drawing of a DOT text, in a library of its own (svg_render_library.h says why).
#include "svg_render_library.h"

#include <graphviz/gvc.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string_view>

namespace {

char* copy_of(std::string_view text) {
  auto* out = static_cast<char*>(std::malloc(text.size() + 1));
  if (out == nullptr) return nullptr;
  std::memcpy(out, text.data(), text.size());
  out[text.size()] = '\0';
  return out;
}

int refuse(char** error, std::string_view why) {
  *error = copy_of(why);
  return 1;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int cellnet_render_svg_main(const char* dot, char** svg,
                                                                            size_t* length, char** error) {
  *svg = nullptr;
  *length = 0;
  *error = nullptr;
  // Each owner frees what it holds on every path out.
  const std::unique_ptr<GVC_t, int (*)(GVC_t*)> context(gvContext(), gvFreeContext);
  if (!context) return refuse(error, "Graphviz could not start (gvContext failed)");
  const std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(agmemread(dot), agclose);
  if (!graph) return refuse(error, "Graphviz could not read the net's DOT text");
  if (gvLayout(context.get(), graph.get(), "dot") != 0) {
    return refuse(error, "Graphviz could not lay the net out (its dot layout plugin is missing?)");
  }
  char* data = nullptr;
  unsigned int size = 0;
  const int rendered = gvRenderData(context.get(), graph.get(), "svg", &data, &size);
  int result = 0;
  if (rendered == 0 && data != nullptr) {
    *svg = copy_of(std::string_view(data, size));
    *length = size;
    if (*svg == nullptr) result = refuse(error, "out of memory for the SVG text");
  } else {
    result = refuse(error, "Graphviz could not draw SVG (its core plugin is missing?)");
  }
  if (data != nullptr) gvFreeRenderData(data);
  gvFreeLayout(context.get(), graph.get());
  return result;
}
