// SPDX-License-Identifier: Apache-2.0
// `cellnet analyze`, `import` and `export --to pnml` as a user runs them (issue 3): JSON keys, --require and
// its exit code 4, --gates, refused PNML with FILE:LINE, and the PNML/YAML round trip.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>

#include "background_cellnet.hpp"
#include "run_command.hpp"
#include "switches_net.hpp"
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

TEST(CliAnalyze, TheDeadlockQuestionSaysWhatWasPreAgglomerated) {
  // `queue` has two producers and one consumer that takes only its token: `use` is fused into each.
  const auto dir = scratch_dir();
  write_file(dir, "two.yaml",
             "net: two\nsemantics: pt\nplaces:\n  - {id: a, tokens: 1}\n  - {id: b, tokens: 1}\n  - queue\n"
             "  - done\ntransitions:\n  - {id: fromA, in: [a], out: [queue]}\n"
             "  - {id: fromB, in: [b], out: [queue]}\n  - {id: use, in: [queue], out: [done]}\n");
  const auto r = run_cellnet("analyze two.yaml --only deadlock --json --quiet --por off", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["removed"]["pre_agglomerated"], 1);
  EXPECT_EQ(j["removed"]["pre_agglomerated_places"], nlohmann::json::array({"queue"}));
  EXPECT_EQ(j["removed"]["transitions_after"], 2);
  EXPECT_EQ(j["deadlocks"][0]["witness"], nlohmann::json::array({"fromA", "use", "fromB", "use"}));
  const auto text = run_cellnet("analyze two.yaml --only deadlock --quiet", dir);
  EXPECT_NE(text.out.find("0 places agglomerated, 1 pre-agglomerated, 0 implicit places removed"), std::string::npos)
      << text.out;
  EXPECT_EQ(run_cellnet("analyze two.yaml --only deadlock --json --quiet --reduce off", dir).out.find("pre_agglom"),
            std::string::npos);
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

const std::string PROPERTIES = "properties:\n"
                               "  - {name: two_on, never: \"on0 and on1\"}\n"
                               "  - {name: conserved, always: \"on0 + off0 == 1\"}\n"
                               "  - {name: can_die, reachable: \"dead\"}\n";

TEST(CliAnalyze, RequireDeadlockFreeStopsAtTheFirstDeadMarking) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(16));  // 131,072 states in all
  const auto r = run_cellnet("analyze s.yaml --json --quiet --require deadlock-free", dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["deadlock"], true);
  EXPECT_EQ(j["partial_reason"], "answered");
  EXPECT_LT(j["states"].get<int>(), 1000);
  EXPECT_EQ(j["deadlocks"][0]["witness"], nlohmann::json::array({"die"}));
  EXPECT_TRUE(j["live"].is_null());
  EXPECT_EQ(j["asked"], nlohmann::json::array({"deadlock"}));
}

TEST(CliAnalyze, TheNetMayFollowTheListOptions) {
  // A list option takes one comma-separated word: the net file after it is the net, not a second entry.
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto required = run_cellnet("analyze --quiet --require deadlock-free fig9.yaml", dir);
  EXPECT_EQ(required.exit_code, 4) << required.err;
  EXPECT_NE(required.err.find("required property 'deadlock-free' does not hold"), std::string::npos) << required.err;
  const auto only = run_cellnet("analyze --quiet --only deadlock,safe fig9.yaml", dir);
  EXPECT_EQ(only.exit_code, 0) << only.err;
  EXPECT_NE(only.out.find("deadlock: yes"), std::string::npos) << only.out;
}

TEST(CliAnalyze, OnlyPrintsTheAskedQuestions) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml", CYCLE);
  const auto r = run_cellnet("analyze cycle.yaml --quiet --only deadlock,safe", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("deadlock: no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("safe: yes"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("live:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("invariants"), std::string::npos) << r.out;
  EXPECT_EQ(run_cellnet("analyze cycle.yaml --only deadlok", dir).exit_code, 2);
}

TEST(CliAnalyze, PropertiesOfTheNetFileAreAnsweredWithWitnesses) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(3) + PROPERTIES);
  const auto r = run_cellnet("analyze s.yaml --json --quiet", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["properties"].size(), 3U);
  EXPECT_EQ(j["properties"][0]["name"], "two_on");
  EXPECT_EQ(j["properties"][0]["kind"], "never");
  EXPECT_EQ(j["properties"][0]["holds"], false);
  EXPECT_EQ(j["properties"][0]["witness"].size(), 2U);
  EXPECT_EQ(j["properties"][1]["holds"], true);
  EXPECT_TRUE(j["properties"][1]["witness"].is_null());
  EXPECT_EQ(j["properties"][2]["holds"], true);
  EXPECT_EQ(j["properties"][2]["witness"], nlohmann::json::array({"die"}));
  const auto text = run_cellnet("analyze s.yaml --quiet --property two_on", dir);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("property two_on (never): does not hold; broken at {"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("conserved"), std::string::npos) << text.out;
}

TEST(CliAnalyze, RequireTakesPropertyNames) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(3) + PROPERTIES);
  EXPECT_EQ(run_cellnet("analyze s.yaml --quiet --require conserved,can_die", dir).exit_code, 0);
  const auto broken = run_cellnet("analyze s.yaml --quiet --require two_on", dir);
  EXPECT_EQ(broken.exit_code, 4);
  EXPECT_NE(broken.err.find("required property 'two_on' does not hold"), std::string::npos) << broken.err;
  const auto unknown = run_cellnet("analyze s.yaml --quiet --property two_of", dir);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("'two_of' is no property of s.yaml (did you mean 'two_on'?)"), std::string::npos)
      << unknown.err;
}

TEST(CliAnalyze, ABadConditionIsRefusedWithFileLineAndColumn) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(1) + "properties:\n  - {name: p, never: \"on0 and (dead\"}\n");
  const auto r = run_cellnet("analyze s.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("s.yaml:12:36: error: expected `)`", 0), 0U) << r.err;
  const auto check = run_cellnet("check s.yaml", dir);
  EXPECT_EQ(check.exit_code, 1);
}

TEST(CliAnalyze, LimitsStopWithTheirReason) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(40));  // far more states than any limit lets through
  const auto timed = run_cellnet("analyze s.yaml --json --quiet --only deadlock --time-limit 0.3 --max-memory 1G", dir);
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  // Stops at the first dead marking or the time limit, whichever comes first; never "no deadlock".
  const auto t = nlohmann::json::parse(timed.out);
  EXPECT_TRUE(t["partial"].get<bool>());
  const auto many = run_cellnet("analyze s.yaml --json --quiet --only safe --max-states 5000", dir);
  ASSERT_EQ(many.exit_code, 0) << many.err;
  const auto m = nlohmann::json::parse(many.out);
  EXPECT_EQ(m["partial_reason"], "max-states");
  EXPECT_TRUE(m["safe"].is_null());
  const auto slow = run_cellnet("analyze s.yaml --json --quiet --only safe --time-limit 0.3 --max-memory 1G", dir);
  EXPECT_EQ(nlohmann::json::parse(slow.out)["partial_reason"], "time-limit") << slow.out;
  EXPECT_EQ(run_cellnet("analyze s.yaml --max-memory lots", dir).exit_code, 2);
}

TEST(CliAnalyze, InterruptPrintsWhatIsKnown) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(40));
  BackgroundCellnet sut({"analyze", "s.yaml", "--json", "--only", "safe,quasi-live", "--max-memory", "1G",
                         "--max-states", "100000000", "--progress"},
                        dir, "analyze");
  // The progress line shows the search is running (and the handler is in place).
  ASSERT_TRUE(eventually([&] { return sut.err().find("states/s") != std::string::npos; }, std::chrono::seconds(120)))
      << sut.err();
  EXPECT_NE(sut.err().find("MiB in use"), std::string::npos) << sut.err();
  sut.signal(SIGINT);
  ASSERT_EQ(sut.wait(std::chrono::seconds(60)), 0) << sut.err();
  const auto j = nlohmann::json::parse(sut.out());
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["partial_reason"], "interrupted");
  EXPECT_GT(j["states"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(j["quasi_live"], true);  // every transition fired early on
}

TEST(CliAnalyze, MalformedPnmlIsRefusedWithFileAndLine) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.pnml", "<pnml>\n<net id=\"n\" type=\"ptnet\"><page id=\"p\">\n<place id=\"a\">\n</page></net></pnml>\n");
  const auto r = run_cellnet("analyze bad.pnml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("bad.pnml:4:1: error: XML: mismatched tag", 0), 0U) << r.err;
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
  EXPECT_EQ(r.err.rfind("col.pnml:2:1: error: coloured", 0), 0U) << r.err;
}

}  // namespace
}  // namespace cellnet::test
