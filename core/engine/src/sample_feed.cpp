// SPDX-License-Identifier: Apache-2.0
#include "cellnet/engine/sample_feed.hpp"

namespace cellnet::engine {

std::size_t feed_sample(Engine& engine, const std::string& name, std::span<const double> values) noexcept {
  const net::CompiledNet& net = engine.net();
  if (net.samples.empty()) return 0;
  const auto it = net.sample_index.find(name);
  if (it == net.sample_index.end()) return 0;
  std::size_t set = 0;
  for (const std::uint32_t entry : it->second) {
    const std::uint32_t k = net.samples[entry].index;
    if (k >= values.size()) continue;
    engine.set_sample(entry, values[k]);
    ++set;
  }
  return set;
}

}  // namespace cellnet::engine
