#pragma once
/// @file Writing a Net in the YAML net format (the inverse of parse_net_yaml), used by `cellnet import`.

#include <string>

#include "cellnet/core/net.hpp"

namespace cellnet::core {

/// The net as a YAML net file; parse_net_yaml(to_yaml(net)) gives back the same net.
/// A net that is not `ce` (or that named its semantics) says `semantics:` explicitly.
std::string to_yaml(const Net& net);

}  // namespace cellnet::core
