// SPDX-License-Identifier: Apache-2.0
// `cellnet workflow` (issue 13 item 6) and derived signals on the command line (item 4), as a user runs them.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cellnet::test
