#pragma once
/// @file PNML (ISO/IEC 15909-2) place/transition nets in and out; cellnet's own data in `<toolspecific tool="cellnet">`.

#include <string>
#include <string_view>

#include "cellnet/core/net.hpp"
#include "cellnet/core/net_loader.hpp"

namespace cellnet::core {

/// Parses a PNML document (P/T nets, nested pages); `file` names it in messages. Never throws.
/// Side loops with equal weights become read arcs. The net is `semantics: pt` unless its toolspecific says ce.
LoadResult parse_pnml(std::string_view text, const std::string& file);

/// Reads and parses one `.pnml` file; no validation, no expansion.
LoadResult read_pnml_file(const std::string& path);

/// Writes a net as PNML: P/T structure any tool reads, read arcs as side loops, gates, capacities and actions
/// in a toolspecific block. parse_pnml(to_pnml(net)) gives back the same net. File paths inside (programs,
/// positions, subnets) are written relative to `output_file`'s directory (empty: the current directory).
std::string to_pnml(const Net& net, const std::string& output_file = {});

}  // namespace cellnet::core
