// SPDX-License-Identifier: Apache-2.0
// `cellnet analyze --formulas` as a user runs it (issue 18 item 2): the contest's FORMULA lines in text, the
// `formulas` key in JSON, and a wrong formula file refused with FILE:LINE:COL.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cycle_net.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

const char* const FORMULAS = R"(<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property><id>cycle-ReachabilityCardinality-2025-00</id><formula>
    <exists-path><finally><integer-le><integer-constant>1</integer-constant>
      <tokens-count><place>busy</place></tokens-count></integer-le></finally></exists-path>
  </formula></property>
  <property><id>cycle-ReachabilityFireability-2025-01</id><formula>
    <all-paths><globally><is-fireable><transition>go</transition><transition>back</transition></is-fireable>
    </globally></all-paths>
  </formula></property>
  <property><id>cycle-UpperBounds-02</id><formula>
    <place-bound><place>idle</place><place>busy</place></place-bound>
  </formula></property>
</property-set>
)";

/// Runs `cellnet analyze cycle.yaml --quiet ARGS` beside the cycle net and the formula file `formulas`.
CommandResult analyze_cycle(const std::string& args, const std::string& formulas = FORMULAS) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml", CYCLE_NET);
  write_file(dir, "f.xml", formulas);
  return run_cellnet("analyze cycle.yaml --quiet " + args, dir);
}

TEST(CliFormulas, TextIsOneContestLinePerFormula) {
  const auto r = analyze_cycle("--formulas f.xml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "FORMULA cycle-ReachabilityCardinality-2025-00 TRUE TECHNIQUES EXPLICIT\n"
            "FORMULA cycle-ReachabilityFireability-2025-01 TRUE TECHNIQUES EXPLICIT\n"
            "FORMULA cycle-UpperBounds-02 1 TECHNIQUES EXPLICIT\n");
}

TEST(CliFormulas, JsonListsTheAnswersAndStatesStored) {
  const auto r = analyze_cycle("--json --formulas f.xml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["formulas"].size(), 3U);
  EXPECT_EQ(j["formulas"][0]["answer"], "TRUE");
  EXPECT_EQ(j["formulas"][2]["id"], "cycle-UpperBounds-02");
  EXPECT_EQ(j["formulas"][2]["answer"], "1");
  EXPECT_EQ(j["states"], 2);
  EXPECT_TRUE(j["properties"].empty());
}

TEST(CliFormulas, AnUndecidedFormulaSaysCannotCompute) {
  const auto r = analyze_cycle("--max-states 1 --formulas f.xml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("FORMULA cycle-UpperBounds-02 CANNOT_COMPUTE\n"), std::string::npos) << r.out;
}

TEST(CliFormulas, AnUnknownPlaceIsRefusedWithFileLineAndColumn) {
  std::string wrong = FORMULAS;
  wrong.replace(wrong.find("<place>busy</place></tokens-count>"), 19, "<place>bussy</place>");
  const auto r = analyze_cycle("--formulas f.xml", wrong);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("f.xml:5:21:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no place 'bussy' (did you mean 'busy'?)"), std::string::npos) << r.err;
}

TEST(CliFormulas, AMissingFormulaFileIsRefused) {
  const auto r = analyze_cycle("--formulas nothing.xml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nothing.xml: error: cannot open the formula file"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
