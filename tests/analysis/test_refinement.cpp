// SPDX-License-Identifier: Apache-2.0
// Macro places' subnets checked as blocks, and the compositional analysis (issue 13 item 5, paper section 4.1).
#include <gtest/gtest.h>

#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/compositional.hpp"
#include "cellnet/analysis/refinement.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::analysis {
namespace {

/// The net as written (macro places kept), asserting that it loads whole.
net::Net as_written(const std::string& path) {
  const auto whole = net::load_net(path);
  EXPECT_TRUE(whole.ok()) << whole.diagnostics.to_string();
  auto read = net::read_net_file(path);
  EXPECT_TRUE(read.net.has_value());
  return *read.net;
}

std::vector<RefinementCheck> checks_of(const std::string& path) { return check_refinements(as_written(path), {}); }

/// A parent net with one macro place `m` refined by the subnet text, in a scratch folder; returns the parent.
std::string parent_with_subnet(const std::string& subnet) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "block.yaml", subnet);
  return test::write_file(dir, "parent.yaml",
                          "net: parent\nplaces:\n  - {id: idle, tokens: 1}\n"
                          "  - {id: m, subnet: block.yaml}\n"
                          "transitions:\n  - {id: enter, in: [idle], out: [m]}\n  - {id: leave, in: [m], out: [idle]}\n");
}

AnalysisReport full_analysis(const std::string& path) {
  const auto whole = net::load_net(path);
  AnalysisOptions options;
  options.questions = question::DEADLOCK | question::SAFE | question::LIVE;
  return analyze(*net::compile(*whole.net), options);
}

CompositionalReport compositional(const std::string& path) {
  const net::Net net = as_written(path);
  return analyze_compositionally(net, check_refinements(net, {}), net.semantics, {});
}

TEST(Refinement, EveryMacroOfThePaperNetsIsAProperRefinement) {
  for (const char* name : {"nets/fig02a_robotic_action_macro.yaml", "nets/fig03_chucking.yaml",
                           "nets/fig04c_pick_and_place_macro.yaml", "nets/carrying.yaml"}) {
    const auto sut = checks_of(test::source_path(name));
    ASSERT_EQ(sut.size(), 1U) << name;
    EXPECT_EQ(sut[0].proper, std::optional<bool>(true)) << name << ": " << describe(sut[0]);
    EXPECT_GT(sut[0].states, 1U) << name;
  }
}

TEST(Refinement, TheDummyPlaceOfFig4bHoldsTheEntryOfThePickAndPlaceBlock) {
  const auto pick = checks_of(test::source_path("nets/fig04c_pick_and_place_macro.yaml"));
  EXPECT_TRUE(pick.at(0).holds_entry);
  const auto action = checks_of(test::source_path("nets/fig02a_robotic_action_macro.yaml"));
  EXPECT_FALSE(action.at(0).holds_entry);
}

TEST(Refinement, ABlockThatCanStopBeforeItsExitIsRefusedWithItsWitness) {
  const auto sut = checks_of(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, b, stuck, x]\n"
      "transitions:\n  - {id: go, in: [a], out: [b]}\n  - {id: finish, in: [b], out: [x]}\n"
      "  - {id: wedge, in: [b], out: [stuck]}\n"));
  ASSERT_EQ(sut.size(), 1U);
  EXPECT_EQ(sut[0].proper, std::optional<bool>(false));
  EXPECT_NE(sut[0].reason.find("stops before its exit"), std::string::npos) << sut[0].reason;
  EXPECT_NE(sut[0].reason.find("m/stuck"), std::string::npos) << sut[0].reason;
  EXPECT_EQ(sut[0].witness, (std::vector<std::string>{"m/go", "m/wedge"}));
  EXPECT_EQ(sut[0].where.line, 4);
  EXPECT_NE(describe(sut[0]).find("macro place 'm'"), std::string::npos);
}

TEST(Refinement, ABlockWithAContactIsRefusedAsUnsafe) {
  const auto sut = checks_of(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, b, c, x]\n"
      "transitions:\n  - {id: fork, in: [a], out: [b, c]}\n  - {id: left, in: [b], out: [x]}\n"
      "  - {id: right, in: [c], out: [x]}\n"));
  ASSERT_EQ(sut.size(), 1U);
  EXPECT_EQ(sut[0].proper, std::optional<bool>(false));
  EXPECT_NE(sut[0].reason.find("not safe"), std::string::npos) << sut[0].reason;
  EXPECT_NE(sut[0].reason.find("'m/x'"), std::string::npos) << sut[0].reason;
  EXPECT_FALSE(sut[0].witness.empty());
}

TEST(Refinement, ABlockThatLeavesATokenBehindIsRefused) {
  const auto sut = checks_of(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, x, left_over]\n"
      "transitions:\n  - {id: go, in: [a], out: [x, left_over]}\n"));
  ASSERT_EQ(sut.size(), 1U);
  EXPECT_EQ(sut[0].proper, std::optional<bool>(false));
  EXPECT_NE(sut[0].reason.find("'m/left_over' still marked"), std::string::npos) << sut[0].reason;
  EXPECT_EQ(sut[0].witness, (std::vector<std::string>{"m/go"}));
}

TEST(Refinement, ABlockThatCanCircleForeverWithoutItsExitIsRefused) {
  const auto loop = checks_of(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, b, c, d, x]\n"
      "transitions:\n  - {id: go, in: [a], out: [b]}\n  - {id: finish, in: [b], out: [x]}\n"
      "  - {id: stray, in: [b], out: [c]}\n  - {id: around, in: [c], out: [d]}\n  - {id: back, in: [d], out: [c]}\n"));
  ASSERT_EQ(loop.size(), 1U);
  EXPECT_EQ(loop[0].proper, std::optional<bool>(false));
  EXPECT_NE(loop[0].reason.find("without ever reaching its exit"), std::string::npos) << loop[0].reason;
}

TEST(Refinement, ATransitionOfTheBlockThatNeverFiresIsRefused) {
  const auto sut = checks_of(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, x, never]\n"
      "transitions:\n  - {id: go, in: [a], out: [x]}\n  - {id: ghost, in: [never], out: [x]}\n"));
  ASSERT_EQ(sut.size(), 1U);
  EXPECT_EQ(sut[0].proper, std::optional<bool>(false));
  EXPECT_NE(sut[0].reason.find("'m/ghost' never fires"), std::string::npos) << sut[0].reason;
}

TEST(Compositional, AgreesWithTheFullExpansionOnThePaperNets) {
  for (const char* name : {"nets/fig02a_robotic_action_macro.yaml", "nets/fig03_chucking.yaml",
                           "nets/fig04c_pick_and_place_macro.yaml"}) {
    const std::string path = test::source_path(name);
    const CompositionalReport sut = compositional(path);
    ASSERT_TRUE(sut.refused.empty()) << name << ": " << sut.refused;
    const AnalysisReport whole = full_analysis(path);
    EXPECT_EQ(sut.safe, whole.safe) << name;
    EXPECT_EQ(sut.deadlock, whole.deadlock) << name;
    EXPECT_EQ(sut.live, whole.live) << name;
    EXPECT_GT(sut.abstract_states, 0U) << name;
    ASSERT_EQ(sut.blocks.size(), 1U) << name;
    EXPECT_GT(sut.blocks[0].states, 0U) << name;
  }
}

TEST(Compositional, ConcludesADeadlockWhereTheExpansionHasOne) {
  // Fig. 2(a) runs its action once and stops: the expanded net has a dead marking, and so must the conclusion.
  const std::string path = test::source_path("nets/fig02a_robotic_action_macro.yaml");
  const CompositionalReport sut = compositional(path);
  ASSERT_TRUE(sut.refused.empty()) << sut.refused;
  EXPECT_EQ(sut.deadlock, std::optional<bool>(true));
  EXPECT_EQ(full_analysis(path).deadlock, std::optional<bool>(true));
  EXPECT_FALSE(sut.deadlocks.empty());
}

TEST(Compositional, TheCarryingNetIsRefusedForItsGateInsideTheBlock) {
  const CompositionalReport sut = compositional(test::source_path("nets/carrying.yaml"));
  EXPECT_NE(sut.refused.find("reads place:to_station/track_subgoal"), std::string::npos) << sut.refused;
  EXPECT_FALSE(sut.live.has_value());
}

TEST(Compositional, IsRefusedWhenAMacroIsNoProperRefinement) {
  const CompositionalReport sut = compositional(parent_with_subnet(
      "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, x, left_over]\n"
      "transitions:\n  - {id: go, in: [a], out: [x, left_over]}\n"));
  EXPECT_NE(sut.refused.find("macro place 'm'"), std::string::npos) << sut.refused;
  EXPECT_NE(sut.refused.find("no proper refinement"), std::string::npos) << sut.refused;
}

TEST(Compositional, IsRefusedWhenASecondTokenCouldEnterABlockWhileItRuns) {
  // Two robots feed one macro: in the abstract net the marked macro place holds the second back, in the
  // expanded net the block's entry is free again once its token has moved on.
  const auto dir = test::scratch_dir();
  test::write_file(dir, "block.yaml",
                   "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, b, x]\n"
                   "transitions:\n  - {id: go, in: [a], out: [b]}\n  - {id: finish, in: [b], out: [x]}\n");
  const std::string path = test::write_file(
      dir, "parent.yaml",
      "net: parent\nplaces:\n  - {id: one, tokens: 1}\n  - {id: two, tokens: 1}\n  - {id: m, subnet: block.yaml}\n"
      "  - done\ntransitions:\n  - {id: first, in: [one], out: [m]}\n  - {id: second, in: [two], out: [m]}\n"
      "  - {id: leave, in: [m], out: [done]}\n");
  const CompositionalReport sut = compositional(path);
  EXPECT_NE(sut.refused.find("second token could enter"), std::string::npos) << sut.refused;
  EXPECT_FALSE(sut.deadlock.has_value());
}

}  // namespace
}  // namespace cellnet::analysis
