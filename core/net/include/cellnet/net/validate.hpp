// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Checking one net on its own: references, ids, weights, capacities, gates.

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::net {

/// Checks one net on its own (references, ids, weights, capacities, gates) without opening subnets.
base::Diagnostics validate(const Net& net);

}  // namespace cellnet::net
