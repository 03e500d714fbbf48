// SPDX-License-Identifier: Apache-2.0
// `cellnet workflow` (issue 13 item 6) and derived signals on the command line (item 4), as a user runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace cellnet::test {
namespace {

TEST(CliWorkflow, TheCarryingWorkFlowBecomesANetThatIsDeadlockFreeAndSafe) {
  const auto dir = scratch_dir();
  const auto made =
      run_cellnet("workflow '" + source_path("nets/workflows/carrying.flow.yaml") + "' -o conceptual.yaml", dir);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  EXPECT_TRUE(made.out.empty());
  const auto checked = run_cellnet("check conceptual.yaml", dir);
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_EQ(checked.out, "conceptual.yaml: ok (9 places, 7 transitions after expansion)\n");
  const auto analysed = run_cellnet("analyze conceptual.yaml --require deadlock-free,safe", dir);
  EXPECT_EQ(analysed.exit_code, 0) << analysed.out << analysed.err;
}

TEST(CliWorkflow, WithoutOutputTheNetGoesToStdout) {
  const auto dir = scratch_dir();
  const auto r = run_cellnet("workflow '" + source_path("nets/workflows/carrying.flow.yaml") + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("# The conceptual net of the work flow"), std::string::npos);
  EXPECT_NE(r.out.find("id: start_loading"), std::string::npos) << r.out;
}

TEST(CliWorkflow, ABadWorkFlowExitsOneWithFileLineColumn) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.flow.yaml", "machines: [{id: arm}]\nsteps:\n  - {id: pick, machine: arn}\n");
  const auto r = run_cellnet("workflow bad.flow.yaml -o out.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.flow.yaml:3:5: error: step 'pick': no machine 'arn' (did you mean 'arm'?)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.yaml"));
  EXPECT_EQ(run_cellnet("workflow missing.flow.yaml", dir).exit_code, 1);
  EXPECT_EQ(run_cellnet("workflow", dir).exit_code, 2);
}

TEST(CliWorkflow, HelpSaysWhatItMakes) {
  const auto r = run_cellnet("workflow --help", scratch_dir());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("conceptual net"), std::string::npos) << r.out;
}

TEST(CliDerivedSignals, CheckAcceptsTheExampleAndRefusesABadExpressionAtItsColumn) {
  const auto dir = scratch_dir();
  EXPECT_EQ(run_cellnet("check '" + source_path("nets/sensing_pick.yaml") + "'", dir).exit_code, 0);
  write_file(dir, "bad.yaml",
             "places: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b], permissive: [ok]}]\n"
             "derived:\n  ok: \"hand.force > 2..5\"\n");
  const auto r = run_cellnet("check bad.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.yaml:4:21: error:"), std::string::npos) << r.err;
}

TEST(CliDerivedSignals, SimPlaysTheSampleScript) {
  const auto dir = scratch_dir();
  const auto r = run_cellnet("sim '" + source_path("nets/sensing_pick.yaml") + "' --signals '" +
                                 source_path("nets/sensing_pick.signals") + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("weak_grip"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lifted"), std::string::npos) << r.out;
}

TEST(CliDerivedSignals, ReplayFeedsTheRecordedSamplesToTheDerivedSignals) {
  // A record as `cellnet trace --record` writes it: the hand's slip sample (values slip, force N, opening
  // mm) makes grip_ok true, and `grip` fires. The replay must feed the sample again to fire it.
  const auto dir = scratch_dir();
  write_file(dir, "grip.yaml",
             "net: grip\nplaces: [{id: waiting, tokens: 1}, gripped]\n"
             "transitions: [{id: grip, in: [waiting], out: [gripped], permissive: [grip_ok]}]\n"
             "derived:\n  grip_ok: \"hand.slip[1] > 2.5\"\n");
  const std::string header =
      R"({"type":"header","format":"cellnet-record","version":1,"from_start":true,"net_file":"grip.yaml",)"
      R"("net_hash":"","net":{"signals":[{"name":"grip_ok","kind":"signal"}]}})";
  write_file(dir, "run.rec",
             header + "\n" +
                 R"({"type":"sample","t":0.5,"device":"hand","sample":"slip","values":[0,1.0,40],"count":3})" "\n"
                 R"({"type":"sample","t":1.0,"device":"hand","sample":"slip","values":[0,3.2,40],"count":3})" "\n"
                 R"({"type":"signal","t":1.0,"signal":"grip_ok","value":true})" "\n"
                 R"({"type":"fire","t":1.0,"transition":"grip"})" "\n"
                 R"({"type":"end","reason":"cell stopped"})" "\n");
  const auto r = run_cellnet("replay run.rec --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["same"], true) << r.out;
  EXPECT_EQ(j["replayed"], 1);
  EXPECT_EQ(j["inputs"], 3);  // two samples and the derived signal's own change (which the engine refuses)
}

}  // namespace
}  // namespace cellnet::test
