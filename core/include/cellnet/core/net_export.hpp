#pragma once
/// @file Writing nets out: YAML (round-trips through the reader), Graphviz DOT, and the compiled table.

#include <string>

#include "cellnet/core/compiled_net.hpp"
#include "cellnet/core/net.hpp"

namespace cellnet::core {

/// The net in the YAML net format. File paths inside are written relative to `output_file`'s directory
/// (empty: relative to the current directory), so the written file reads back to the same net.
std::string to_yaml(const Net& net, const std::string& output_file = {});

/// Graphviz: places as circles (marked ones filled, with their token count), transitions as boxes,
/// read arcs both ways, gates as dashed arcs from signal nodes (inhibitive ones end in a circle).
std::string to_dot(const CompiledNet& net);

/// The paper's tabular form: places, transitions with input/output/read masks and gates, signals, actions.
std::string to_table(const CompiledNet& net);

}  // namespace cellnet::core
