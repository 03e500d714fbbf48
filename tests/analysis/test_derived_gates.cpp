// SPDX-License-Identifier: Apache-2.0
// The analyser's view of derived signals (issue 13 item 4): a free gate, unless --gates fixes every input, then
// its value.
#include <gtest/gtest.h>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::analysis {
namespace {

const char* const NET = R"(net: gated
places: [{id: idle, tokens: 1}, busy]
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [ready]}
  - {id: back, in: [busy], out: [idle]}
derived:
  ready: "a and not b"
  strong: "hand.slip[1] > 2.5 and a"
)";

AnalysisReport analysed(const char* text, std::map<std::string, bool> fixed) {
  auto loaded = net::load_net_text(text, "gated.yaml");
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  AnalysisOptions options;
  options.fixed_gates = std::move(fixed);
  return analyze(*net::compile(loaded.net.value_or(net::Net{})), options);
}

TEST(DerivedGates, AreFreeWhenTheirInputsAre) {
  const auto sut = analysed(NET, {{"a", true}});  // b free: ready may be either
  EXPECT_EQ(sut.states, 2U);
  EXPECT_EQ(sut.deadlock, false);
  EXPECT_EQ(sut.live, true);
}

TEST(DerivedGates, AreEvaluatedWhenGatesFixEveryInput) {
  const auto sut = analysed(NET, {{"a", true}, {"b", true}});  // ready = a and not b = false
  EXPECT_EQ(sut.states, 1U);
  EXPECT_EQ(sut.deadlock, true);
  ASSERT_FALSE(sut.deadlocks.empty());
  EXPECT_EQ(sut.deadlocks.front().waits_on, std::vector<std::string>{"ready"});
  EXPECT_EQ(analysed(NET, {{"a", true}, {"b", false}}).deadlock, false);
}

TEST(DerivedGates, ASampleComparisonStaysFree) {
  const auto sut = analysed(R"(net: g
places: [{id: idle, tokens: 1}, busy]
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [strong]}
  - {id: back, in: [busy], out: [idle]}
derived: {strong: "hand.slip[1] > 2.5 and a"}
)", {{"a", true}});
  EXPECT_EQ(sut.states, 2U);
}

TEST(DerivedGates, TheExampleNetIsDeadlockFreeAndSafe) {
  auto loaded = net::load_net(test::source_path("nets/sensing_pick.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto sut = analyze(*net::compile(*loaded.net), AnalysisOptions{});
  EXPECT_EQ(sut.deadlock, false);
  EXPECT_EQ(sut.safe, true);
  EXPECT_EQ(sut.live, true);
}

}  // namespace
}  // namespace cellnet::analysis
