// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The paper's tabular form of a compiled net.

#include <string>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {

/// The paper's tabular form: places, transitions with input/output/read masks and gates, signals, actions.
std::string to_table(const CompiledNet& net);

}  // namespace cellnet::net
