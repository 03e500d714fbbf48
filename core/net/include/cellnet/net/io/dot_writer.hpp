// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Writing a compiled net as Graphviz DOT.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {

/// Graphviz: places as circles (marked ones filled, with their token count), transitions as boxes,
/// read arcs both ways, gates as dashed arcs from signal nodes (inhibitive ones end in a circle).
std::string to_dot(const CompiledNet& net);

/// What to point out in a drawing of the net: a firing sequence and the marking it ends in (`analyze
/// --witness-dot` draws a deadlock's witness and its dead marking), named by the net's ids.
struct DotHighlight {
  std::vector<std::string> path;                      ///< transition ids in firing order
  std::map<std::string, std::uint32_t> marking;       ///< the marking reached: marked places and their tokens
  std::string caption;                                ///< a line under the graph, e.g. what the marking is
};

/// The same drawing with `highlight` shown: the path's transitions filled orange and labelled with their steps
/// (#1, #2, ...), the arcs it uses drawn bold, and the marking's places filled red with their tokens; the
/// initial marking is then only written beside its places.
std::string to_dot(const CompiledNet& net, const DotHighlight& highlight);

}  // namespace cellnet::net
