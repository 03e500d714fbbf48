// SPDX-License-Identifier: Apache-2.0
// The plain search: written for clarity, not speed, and independent of the explorer's store and kernels.
#include "baseline_search.hpp"

#include <unordered_set>
#include <vector>

namespace cellnet::bench {

std::pair<std::uint64_t, std::uint64_t> explore_baseline(const net::CompiledNet& net) {
  const std::size_t np = net.place_count();
  const std::size_t nt = net.transition_count();
  const std::size_t words = (np + 63) / 64;
  using Bits = std::vector<std::uint64_t>;
  struct BitsHash {
    std::size_t operator()(const Bits& b) const {
      std::size_t h = 0;
      for (auto w : b) h ^= std::hash<std::uint64_t>{}(w) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      return h;
    }
  };
  std::vector<Bits> need(nt, Bits(words, 0));
  std::vector<Bits> pre(nt, Bits(words, 0));
  std::vector<Bits> post(nt, Bits(words, 0));
  for (std::size_t t = 0; t < nt; ++t) {
    for (const auto& a : net.inputs[t]) {
      need[t][a.place / 64] |= 1ULL << (a.place % 64);
      pre[t][a.place / 64] |= 1ULL << (a.place % 64);
    }
    for (const auto& a : net.reads[t]) need[t][a.place / 64] |= 1ULL << (a.place % 64);
    for (const auto& a : net.outputs[t]) post[t][a.place / 64] |= 1ULL << (a.place % 64);
  }
  Bits initial(words, 0);
  for (std::size_t p = 0; p < np; ++p) {
    if (net.initial[p] != 0) initial[p / 64] |= 1ULL << (p % 64);
  }
  std::unordered_set<Bits, BitsHash> seen;
  std::vector<Bits> queue;
  seen.insert(initial);
  queue.push_back(initial);
  std::uint64_t edges = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Bits m = queue[head];
    for (std::size_t t = 0; t < nt; ++t) {
      bool ok = true;
      for (std::size_t k = 0; k < words && ok; ++k) ok = (m[k] & need[t][k]) == need[t][k];
      if (!ok) continue;
      Bits next(words);
      for (std::size_t k = 0; k < words; ++k) next[k] = (m[k] & ~pre[t][k]) | post[t][k];
      ++edges;
      if (seen.insert(next).second) queue.push_back(std::move(next));
    }
  }
  return {seen.size(), edges};
}

}  // namespace cellnet::bench
