#pragma once
/// @file Checking one net on its own: references, ids, weights, capacities, gates.

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::core {

/// Checks one net on its own (references, ids, weights, capacities, gates) without opening subnets.
Diagnostics validate(const Net& net);

}  // namespace cellnet::core
