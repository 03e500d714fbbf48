// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the tests of the reductions share: the options that turn each reduction on or off, and the replay of a
// witness on a compiled net under the pt rule (a witness must be a firing sequence of the original net).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "net_text.hpp"

namespace cellnet::test {

/// A net written inline, compiled under pt.
inline std::shared_ptr<const net::CompiledNet> pt(const std::string& yaml) {
  return net::compile(net_from_text(yaml), net::Semantics::PT);
}

/// `questions` without a state limit, with the stubborn sets when `por` and the structural rules when
/// `structural`.
inline analysis::AnalysisOptions asking(std::uint32_t questions, bool por, bool structural) {
  analysis::AnalysisOptions options;
  options.questions = questions;
  options.max_states = 0;
  options.partial_order = por;
  options.structural = structural;
  return options;
}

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
