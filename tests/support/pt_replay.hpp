// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replays a witness on a compiled net under the pt rule, for the tests of the reductions (their witnesses must
// be firing sequences of the original net).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::test {

/// Whether every input and read place of `t` holds its arc's weight in `m`.
inline bool pt_enabled(const net::CompiledNet& net, net::TransitionId t, const std::vector<std::uint32_t>& m) {
  for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
    for (const auto& a : *arcs) {
      if (m[a.place] < a.weight) return false;
    }
  }
  return true;
}

/// The marking after firing `witness` from the initial marking under pt; fails the test when a transition of
/// it is unknown or not enabled on the way.
inline std::vector<std::uint32_t> replay(const net::CompiledNet& net, const std::vector<std::string>& witness) {
  std::vector<std::uint32_t> m = net.initial;
  for (const auto& id : witness) {
    const auto t = net.find_transition(id);
    EXPECT_GE(t, 0) << id;
    if (t < 0) return m;
    EXPECT_TRUE(pt_enabled(net, static_cast<net::TransitionId>(t), m)) << id << " is not enabled on the way";
    for (const auto& a : net.inputs[t]) m[a.place] -= std::min(m[a.place], a.weight);
    for (const auto& a : net.outputs[t]) m[a.place] += a.weight;
  }
  return m;
}

/// Whether no transition is enabled in `m` under pt.
inline bool pt_dead(const net::CompiledNet& net, const std::vector<std::uint32_t>& m) {
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (pt_enabled(net, t, m)) return false;
  }
  return true;
}

}  // namespace cellnet::test
