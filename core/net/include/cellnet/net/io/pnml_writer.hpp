// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Writing a net as PNML (ISO/IEC 15909-2); cellnet's own data in `<toolspecific tool="cellnet">`.

#include <string>

#include "cellnet/net/net.hpp"

namespace cellnet::net {

/// Writes a net as PNML: P/T structure any tool reads, read arcs as side loops, gates, capacities and actions
/// in a toolspecific block. parse_pnml(to_pnml(net)) gives back the same net. File paths inside (programs,
/// positions, subnets) are written relative to `output_file`'s directory (empty: the current directory).
std::string to_pnml(const Net& net, const std::string& output_file = {});

}  // namespace cellnet::net
