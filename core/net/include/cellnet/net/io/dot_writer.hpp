// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Writing a compiled net as Graphviz DOT.

#include <string>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {

/// Graphviz: places as circles (marked ones filled, with their token count), transitions as boxes,
/// read arcs both ways, gates as dashed arcs from signal nodes (inhibitive ones end in a circle).
std::string to_dot(const CompiledNet& net);

}  // namespace cellnet::net
