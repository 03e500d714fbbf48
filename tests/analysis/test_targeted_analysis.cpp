// SPDX-License-Identifier: Apache-2.0
// Answering only what is asked (issue 18, items 0, 1 and 5): a search stops once every asked question is
// decided, keeps no graph unless liveness asks for it, decides the net's properties with shortest witnesses,
// stops cleanly on its limits, and its store widens its state numbers instead of capping them.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "net_text.hpp"
#include "state_space/store.hpp"
#include "switches_net.hpp"

namespace cellnet::test {
namespace {

using analysis::question::DEADLOCK;
using analysis::question::LIVE;
using analysis::question::PROPERTIES;
using analysis::StopReason;

analysis::AnalysisOptions asking(std::uint32_t questions) {
  analysis::AnalysisOptions options;
  options.questions = questions;
  options.max_states = 0;
  return options;
}

TEST(TargetedAnalysis, DeadlockQuestionStopsAtTheFirstDeadMarking) {
  const auto net = compile_text(switches(10));
  const auto sut = analysis::analyze(*net, asking(DEADLOCK));
  ASSERT_EQ(sut.deadlock, true);
  EXPECT_EQ(sut.partial_reason, StopReason::ANSWERED);
  EXPECT_TRUE(sut.partial);
  EXPECT_LT(sut.states, 100U);  // the whole space has 2 * 1024 states
  ASSERT_FALSE(sut.deadlocks.empty());
  EXPECT_EQ(sut.deadlocks.front().witness, std::vector<std::string>{"die"});
  EXPECT_FALSE(sut.live.has_value());  // not asked
  EXPECT_TRUE(sut.p_invariants.invariants.empty());
}

TEST(TargetedAnalysis, FullReportStillSearchesEverything) {
  const auto net = compile_text(switches(6));
  const auto sut = analysis::analyze(*net, analysis::AnalysisOptions{});
  EXPECT_FALSE(sut.partial);
  EXPECT_EQ(sut.states, 128U);
  EXPECT_EQ(sut.deadlock_count, 64U);
  EXPECT_EQ(sut.live, false);
  EXPECT_EQ(sut.reversible, false);
}

TEST(TargetedAnalysis, LivenessWithADeadlockIsDecidedWithoutTheWholeGraph) {
  const auto net = compile_text(switches(10));
  const auto sut = analysis::analyze(*net, asking(LIVE));
  EXPECT_EQ(sut.live, false);
  EXPECT_EQ(sut.partial_reason, StopReason::ANSWERED);
}

TEST(TargetedAnalysis, DeadlockFreeNeedsTheWholeSpaceAndSaysSo) {
  const auto net = compile_text("net: c\nplaces:\n  - {id: a, tokens: 1}\n  - b\ntransitions:\n"
                                "  - {id: go, in: [a], out: [b]}\n  - {id: back, in: [b], out: [a]}\n");
  const auto sut = analysis::analyze(*net, asking(DEADLOCK));
  EXPECT_EQ(sut.deadlock, false);
  EXPECT_FALSE(sut.partial);
  EXPECT_EQ(sut.states, 2U);
}

/// The switches net with its properties bound.
std::vector<net::Property> properties_of(const std::string& yaml, const net::CompiledNet& net) {
  base::Diagnostics d;
  auto out = net::bind_properties(net_from_text(yaml), net, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  return out;
}

TEST(TargetedAnalysis, PropertiesAreDecidedWithShortestWitnesses) {
  const std::string yaml = switches(4) +
                           "properties:\n"
                           "  - {name: two_on, never: \"on0 and on1\"}\n"
                           "  - {name: conserved, always: \"on0 + off0 == 1\"}\n"
                           "  - {name: can_die, reachable: \"dead and not enabled(up0)\"}\n"
                           "  - {name: never_dead_and_alive, never: \"dead and alive\"}\n";
  const auto net = compile_text(yaml);
  auto options = asking(PROPERTIES);
  options.properties = properties_of(yaml, *net);
  const auto sut = analysis::analyze(*net, options);
  ASSERT_EQ(sut.properties.size(), 4U);
  EXPECT_EQ(sut.properties[0].holds, false);
  ASSERT_TRUE(sut.properties[0].witness.has_value());
  EXPECT_EQ(sut.properties[0].witness->witness.size(), 2U);  // up0 and up1, in some order
  EXPECT_EQ(sut.properties[1].holds, true);
  EXPECT_FALSE(sut.properties[1].witness.has_value());
  EXPECT_EQ(sut.properties[2].holds, true);
  ASSERT_TRUE(sut.properties[2].witness.has_value());
  EXPECT_EQ(sut.properties[2].witness->witness, std::vector<std::string>{"die"});
  EXPECT_EQ(sut.properties[3].holds, true);
  EXPECT_FALSE(sut.partial);  // two of them hold: only the whole space shows it
}

TEST(TargetedAnalysis, BrokenPropertiesAloneStopTheSearchEarly) {
  const std::string yaml = switches(10) + "properties:\n  - {name: up, never: \"on3\"}\n";
  const auto net = compile_text(yaml);
  auto options = asking(PROPERTIES);
  options.properties = properties_of(yaml, *net);
  const auto sut = analysis::analyze(*net, options);
  ASSERT_EQ(sut.properties.size(), 1U);
  EXPECT_EQ(sut.properties[0].holds, false);
  EXPECT_EQ(sut.properties[0].witness->witness, std::vector<std::string>{"up3"});
  EXPECT_EQ(sut.partial_reason, StopReason::ANSWERED);
}

TEST(SearchLimits, InterruptStopsWithWhatIsKnown) {
  const auto net = compile_text(switches(12));
  std::atomic<bool> stop{true};
  auto options = analysis::AnalysisOptions{};
  options.max_states = 0;
  options.interrupt = &stop;
  const auto sut = analysis::analyze(*net, options);
  EXPECT_TRUE(sut.partial);
  EXPECT_EQ(sut.partial_reason, StopReason::INTERRUPTED);
  EXPECT_GE(sut.states, 1U);
  EXPECT_FALSE(sut.deadlock.has_value() && !*sut.deadlock);  // never "no deadlock" from a cut search
}

TEST(SearchLimits, PassedDeadlineStopsAsTimeLimit) {
  const auto net = compile_text(switches(12));
  auto options = analysis::AnalysisOptions{};
  options.max_states = 0;
  options.deadline = std::chrono::steady_clock::now();
  const auto sut = analysis::analyze(*net, options);
  EXPECT_EQ(sut.partial_reason, StopReason::TIME_LIMIT);
}

TEST(SearchLimits, MaxStatesAndMaxMemoryNameThemselves) {
  const auto net = compile_text(switches(12));
  auto options = analysis::AnalysisOptions{};
  options.max_states = 100;
  EXPECT_EQ(analysis::analyze(*net, options).partial_reason, StopReason::MAX_STATES);
  options.max_states = 0;
  options.max_memory = 1;  // less than any process holds
  const auto sut = analysis::analyze(*net, options);
  EXPECT_EQ(sut.partial_reason, StopReason::MAX_MEMORY);
  EXPECT_TRUE(sut.partial);
}

TEST(StateStore, StateNumbersWidenInsteadOfCapping) {
  // Four-bit state numbers at first: the store must widen them five times to hold 10,000 states.
  analysis::StateSpace::Store sut(4, 4);
  constexpr std::uint32_t COUNT = 10'000;
  std::uint8_t bytes[4 + analysis::state_space::MARKING_SLACK] = {};
  for (std::uint32_t i = 0; i < COUNT; ++i) {
    std::memcpy(bytes, &i, 4);
    const auto [state, inserted] = sut.find_or_insert(bytes, sut.hash(bytes), true);
    ASSERT_TRUE(inserted);
    ASSERT_EQ(state, i);
  }
  EXPECT_GE(sut.id_bits(), 14U);
  EXPECT_EQ(sut.size(), COUNT);
  for (std::uint32_t i = 0; i < COUNT; ++i) {
    std::memcpy(bytes, &i, 4);
    ASSERT_EQ(sut.find(bytes, sut.hash(bytes)), i);
  }
  const std::uint32_t absent = COUNT + 1;
  std::memcpy(bytes, &absent, 4);
  EXPECT_EQ(sut.find(bytes, sut.hash(bytes)), UINT32_MAX);
}

}  // namespace
}  // namespace cellnet::test
