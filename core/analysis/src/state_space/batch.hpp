// SPDX-License-Identifier: Apache-2.0
#pragma once
// The successors the explorer makes for a state (Batch) or for a slice of states on one thread (Slice).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "state_space/store.hpp"

namespace cellnet::analysis::state_space {

/// Successor markings packed `stride` apart (with MARKING_SLACK bytes past them), their hashes and the transitions
/// fired (a group's first enabled member in `each_enabled`'s order, the parent of a new state; then in `also` its
/// other enabled members); the first `count` entries are valid. Grown, never shrunk: the search writes by index.
struct Batch {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> hashes;
  std::vector<net::TransitionId> fired;
  std::vector<std::uint32_t> also_end;  // per entry: its members end at also[also_end]
  std::vector<net::TransitionId> also;
  std::size_t count = 0;
  std::size_t also_count = 0;
  void clear() {
    count = 0;
    also_count = 0;
  }
  /// The other members that entry k stands for.
  [[nodiscard]] std::span<const net::TransitionId> also_of(std::size_t k) const {
    const std::uint32_t first = k == 0 ? 0 : also_end[k - 1];
    return {also.data() + first, also_end[k] - first};
  }
  /// Room for `more` successors and as many other members after those held now.
  void make_room(std::size_t more, std::size_t stride) {
    if (also_count + more > also.size()) also.resize(std::max(also_count + more, also.size() * 2));
    if (count + more <= fired.size()) return;
    const std::size_t n = std::max<std::size_t>(count + more, fired.size() * 2);
    bytes.resize(n * stride + MARKING_SLACK);
    hashes.resize(n);
    fired.resize(n);
    also_end.resize(n);
  }
};

/// The successors one worker made for a slice of states, with what it found of them in the store.
struct Slice {
  Batch successors;
  std::vector<StateId> known;        // per successor: its state, or UINT32_MAX when not stored
  std::vector<std::uint32_t> begin;  // per state of the slice, into the lists above (plus one end)
  bool fits = true;                  // false: a successor does not fit the marking mode
};

}  // namespace cellnet::analysis::state_space
