// SPDX-License-Identifier: Apache-2.0
// Refinement checks and `analyze --compositional` on the command line (issue 13 item 5), as a user runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace cellnet::test {
namespace {

/// A parent net whose macro place `m` (line 4) is refined by a block that leaves a token behind.
void write_leaky_macro(const std::filesystem::path& dir) {
  write_file(dir, "block.yaml",
             "net: block\ninterface: {entry: [a], exit: [x]}\nplaces: [a, x, left_over]\n"
             "transitions:\n  - {id: go, in: [a], out: [x, left_over]}\n");
  write_file(dir, "parent.yaml",
             "net: parent\nplaces:\n  - {id: idle, tokens: 1}\n  - {id: m, subnet: block.yaml}\n"
             "transitions:\n  - {id: enter, in: [idle], out: [m]}\n  - {id: leave, in: [m], out: [idle]}\n");
}

TEST(CliRefinement, AnalyzeJsonHasARefinementObjectPerMacro) {
  const auto r = run_cellnet("analyze '" + source_path("nets/fig03_chucking.yaml") + "' --json -q", scratch_dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("refinement")) << r.out;
  EXPECT_EQ(j["refinement"]["loading"]["proper"], true);
  EXPECT_GT(j["refinement"]["loading"]["states"].get<int>(), 1);
}

TEST(CliRefinement, RequireRefinementExitsFourNamingTheMacroAndItsLine) {
  const auto dir = scratch_dir();
  write_leaky_macro(dir);
  const auto r = run_cellnet("analyze parent.yaml --require refinement -q", dir);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("parent.yaml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("macro place 'm' (subnet"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'m/left_over' still marked"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("after [ m/go ]"), std::string::npos) << r.err;
  const auto fine = run_cellnet("analyze '" + source_path("nets/carrying.yaml") + "' --require refinement -q", dir);
  EXPECT_EQ(fine.exit_code, 0) << fine.out << fine.err;
}

TEST(CliRefinement, CheckWarnsAboutAnImproperRefinementButAcceptsTheNet) {
  const auto dir = scratch_dir();
  write_leaky_macro(dir);
  const auto r = run_cellnet("check parent.yaml", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("parent.yaml:4:5: warning: macro place 'm'"), std::string::npos) << r.err;
  const auto json = run_cellnet("check parent.yaml --json", dir);
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), 1U) << json.out;
  EXPECT_EQ(j[0]["severity"], "warning");
  const auto paper = run_cellnet("check '" + source_path("nets/carrying.yaml") + "' --json", dir);
  EXPECT_EQ(paper.out, "[]\n");
}

TEST(CliRefinement, CompositionalConcludesWhatTheFullExpansionSays) {
  const auto dir = scratch_dir();
  const std::string net = "'" + source_path("nets/fig04c_pick_and_place_macro.yaml") + "'";
  const auto sut = run_cellnet("analyze " + net + " --compositional --json -q", dir);
  ASSERT_EQ(sut.exit_code, 0) << sut.err;
  const auto whole = run_cellnet("analyze " + net + " --only deadlock,safe,live --json -q", dir);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto c = nlohmann::json::parse(sut.out);
  const auto w = nlohmann::json::parse(whole.out);
  EXPECT_TRUE(c["refused"].is_null()) << sut.out;
  EXPECT_EQ(c["deadlock"], w["deadlock"]);
  EXPECT_EQ(c["safe"], w["safe"]);
  EXPECT_EQ(c["live"], w["live"]);
  EXPECT_GT(c["abstract"]["states"].get<int>(), 0);
  EXPECT_GT(c["blocks"]["robot"].get<int>(), 0);
  EXPECT_EQ(c["refinement"]["robot"]["proper"], true);
}

TEST(CliRefinement, CompositionalRefusesWhatItCannotConclude) {
  const auto dir = scratch_dir();
  write_leaky_macro(dir);
  const auto r = run_cellnet("analyze parent.yaml --compositional --require deadlock-free -q", dir);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("no conclusion for the expanded net: macro place 'm'"), std::string::npos) << r.out;
  EXPECT_EQ(run_cellnet("analyze parent.yaml --compositional --only deadlock", dir).exit_code, 2);
  const auto wrong = run_cellnet("analyze parent.yaml --compositional --require contact-free", dir);
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("no answer of --compositional"), std::string::npos) << wrong.err;
}

}  // namespace
}  // namespace cellnet::test
