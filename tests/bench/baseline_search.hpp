// SPDX-License-Identifier: Apache-2.0
#pragma once
// The plain search the explorer is measured against (issue 3): test and benchmark code, not part of the
// production library. bench_analysis and tests/analysis compile it in.

#include <cstdint>
#include <utility>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::bench {

/// Breadth-first, every transition tested at every state with bit masks, markings in a std::unordered_set of bit
/// vectors. Returns {states, edges}; 1-safe nets only, gates and capacities ignored.
std::pair<std::uint64_t, std::uint64_t> explore_baseline(const net::CompiledNet& net);

}  // namespace cellnet::bench
