// `cellnet analyze`, `import` and `export --to pnml` as a user runs them (issue 3): JSON keys, --require and
// its exit code 4, --gates, refused PNML with FILE:LINE, and the PNML/YAML round trip.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "two_robot_deadlock.hpp"

namespace cellnet::test {
namespace {

const char* const CYCLE = R"(net: cycle
places:
  - {id: idle, tokens: 1}
  - busy
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [start]}
  - {id: back, in: [busy], out: [idle]}
)";

TEST(CliAnalyze, JsonReportsTheDeadlockWithItsWitness) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto r = run_cellnet("analyze fig9.yaml --json --quiet", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["states"], 6);
  EXPECT_EQ(j["edges"], 8);
  EXPECT_EQ(j["deadlock"], true);
  EXPECT_EQ(j["deadlock_count"], 1);
  EXPECT_EQ(j["deadlocks"][0]["witness"].size(), 2U);
  EXPECT_EQ(j["live"], false);
  EXPECT_EQ(j["partial"], false);
  EXPECT_TRUE(j["contact"].is_array());
}

TEST(CliAnalyze, RequireDeadlockFreeFailsWithExitFour) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto r = run_cellnet("analyze fig9.yaml --quiet --require deadlock-free,safe", dir);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("required property 'deadlock-free' does not hold"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("'safe'"), std::string::npos) << r.err;
}

TEST(CliAnalyze, RequireHoldsOnALiveCycle) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml", CYCLE);
  const auto r = run_cellnet("analyze cycle.yaml --quiet --require deadlock-free,live,safe,contact-free", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliAnalyze, GatesFileFixesAGateAndTheDeadlockNamesIt) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml", CYCLE);
  write_file(dir, "gates.txt", "# the operator never starts\nstart: false\n");
  const auto r = run_cellnet("analyze cycle.yaml --json --quiet --gates gates.txt", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["deadlock"], true);
  EXPECT_EQ(j["deadlocks"][0]["waits_on"], nlohmann::json::array({"start"}));
}

TEST(CliAnalyze, UnknownRequirementIsAUsageError) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml", CYCLE);
  EXPECT_EQ(run_cellnet("analyze cycle.yaml --require fast", dir).exit_code, 2);
}

TEST(CliAnalyze, MaxStatesGivesPartialWithNullVerdicts) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto r = run_cellnet("analyze fig9.yaml --json --quiet --max-states 2", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["partial"], true);
  EXPECT_TRUE(j["live"].is_null());
  EXPECT_TRUE(j["reversible"].is_null());
}

TEST(CliAnalyze, MalformedPnmlIsRefusedWithFileAndLine) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.pnml", "<pnml>\n<net id=\"n\" type=\"ptnet\"><page id=\"p\">\n<place id=\"a\">\n</page></net></pnml>\n");
  const auto r = run_cellnet("analyze bad.pnml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("bad.pnml:4:1: XML: mismatched tag", 0), 0U) << r.err;
}

TEST(CliImport, PnmlToYamlAndBackKeepsTheNet) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  ASSERT_EQ(run_cellnet("export fig9.yaml --to pnml -o fig9.pnml", dir).exit_code, 0);
  const auto imported = run_cellnet("import fig9.pnml -o back.yaml", dir);
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const auto a = run_cellnet("analyze fig9.yaml --json --quiet --semantics pt", dir);
  const auto b = run_cellnet("analyze back.yaml --json --quiet --semantics pt", dir);
  const auto c = run_cellnet("analyze fig9.pnml --json --quiet --semantics pt", dir);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out);
  auto jb = nlohmann::json::parse(b.out);
  auto jc = nlohmann::json::parse(c.out);
  for (auto* j : {&ja, &jb, &jc}) j->erase("net");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(ja, jc);
  // The ce semantics of the YAML net travels in the PNML toolspecific block.
  EXPECT_EQ(nlohmann::json::parse(run_cellnet("analyze fig9.pnml --json --quiet", dir).out)["semantics"], "ce");
  const auto again = run_cellnet("export back.yaml --to pnml -o again.pnml", dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_all(dir / "again.pnml"), read_all(dir / "fig9.pnml"));
}

TEST(CliImport, ColouredNetIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "col.pnml",
             "<pnml>\n<net id=\"n\" type=\"http://www.pnml.org/version-2009/grammar/symmetricnet\"/>\n</pnml>\n");
  const auto r = run_cellnet("import col.pnml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("col.pnml:2:1: coloured", 0), 0U) << r.err;
}

}  // namespace
}  // namespace cellnet::test
