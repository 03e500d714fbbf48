// SPDX-License-Identifier: Apache-2.0
// `cellnet choose` (paper Fig. 6, 7): the upper level chooses the task of an `external` conflict on a live cell,
// from another process; the choice is listed by status, named by why, journaled, traced and replayed, and it
// survives a reload. A split cell passes it to the controller that holds the conflict.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "background_cellnet.hpp"
#include "live_cell.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

/// The Fig. 6 net run with a scripted arm: each task takes 0.2 s.
std::string write_fig06_cell(const std::filesystem::path& dir) {
  const std::string cell = unique_cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: " + source_path("nets/fig06_task_selection.yaml") + "\nplugin_dirs: [" +
                 std::string(CELLNET_BINARY_DIR) +
                 "/lib]\njournal: cell.journal\ndevices:\n"
                 "  - {name: arm, plugin: scripted, params: {duration: 0.2, log_commands: true}}\n"
                 "limits: {heartbeat_s: 5}\n");
  return cell;
}

/// The status once the cell waits for a choice again after `firings` firings.
json waiting_for_choice(const std::string& cell, const std::filesystem::path& dir, std::uint64_t firings) {
  return wait_for_status(cell, dir, [&](const json& s) {
    return s["firings"] == firings && s["choices"].size() == 1 && s["devices"][0]["command"].is_null();
  });
}

TEST(CliChoose, TheUpperLevelChoosesTheTaskOfTheFig6CellFromAnotherProcess) {
  const auto dir = scratch_dir();
  const std::string cell = write_fig06_cell(dir);
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "run");
  ASSERT_TRUE(eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; })) << run.err();
  BackgroundCellnet recorder({"trace", cell, "--record", "run.rec"}, dir, "recorder");
  ASSERT_TRUE(eventually([&] { return recorder.err().find("trace: following") != std::string::npos; }))
      << recorder.err();

  // The net waits at its decision place: status lists the conflict, why names the clause.
  json status = waiting_for_choice(cell, dir, 0);
  ASSERT_EQ(status["choices"].size(), 1U) << status.dump();
  EXPECT_EQ(status["choices"][0]["conflict"], "selecting");
  EXPECT_EQ(status["choices"][0]["candidates"], json::array({"select_drilling", "select_deburring"}));
  const auto text = run_cellnet("status " + cell, dir);
  EXPECT_NE(text.out.find("choice at selecting, waiting for `cellnet choose " + cell +
                          " TRANSITION`: select_drilling select_deburring"),
            std::string::npos)
      << text.out;
  const auto why = run_cellnet("why " + cell + " select_deburring --json", dir);
  ASSERT_EQ(why.exit_code, 0) << why.err;
  const json clauses = json::parse(why.out)["clauses"];
  ASSERT_EQ(clauses.size(), 1U) << why.out;
  EXPECT_EQ(clauses[0]["clause"], "choice_pending");
  EXPECT_EQ(clauses[0]["subject"], "select_deburring");

  // Refusals: an unknown transition (with a did-you-mean), one that is no pending candidate, a usage error.
  auto refused = run_cellnet("choose " + cell + " select_deburing", dir);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("has no transition 'select_deburing' (did you mean 'select_deburring'?)"),
            std::string::npos)
      << refused.err;
  refused = run_cellnet("choose " + cell + " drilling_done", dir);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("'drilling_done' is not a candidate of a pending choice (pending: selecting: "
                             "select_drilling, select_deburring)"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(run_cellnet("choose " + cell, dir).exit_code, 2);
  EXPECT_EQ(run_cellnet("choose nosuchcell" + std::to_string(getpid()) + " select_drilling", dir).exit_code, 5);

  // A reload keeps the pending choice (the same net again: generation 1).
  const auto reload = run_cellnet("reload " + cell + " " + source_path("nets/fig06_task_selection.yaml"), dir);
  ASSERT_EQ(reload.exit_code, 0) << reload.out << reload.err;
  status = wait_for_status(cell, dir, [](const json& s) { return s["net"]["generation"] == 1; });
  EXPECT_EQ(status["choices"].size(), 1U) << status.dump();

  // The choice, from this process: deburring runs, then the net waits for the next choice.
  const auto chose = run_cellnet("choose " + cell + " select_deburring", dir);
  ASSERT_EQ(chose.exit_code, 0) << chose.err;
  EXPECT_EQ(chose.out, cell + ": chose select_deburring in the conflict at selecting (not select_drilling)\n");
  status = waiting_for_choice(cell, dir, 2);
  EXPECT_EQ(status["firings"], 2) << status.dump();
  const auto json_choice = run_cellnet("choose " + cell + " select_drilling --json", dir);
  ASSERT_EQ(json_choice.exit_code, 0) << json_choice.err;
  const json answer = json::parse(json_choice.out);
  EXPECT_EQ(answer["chosen"], "select_drilling");
  EXPECT_EQ(answer["conflict"], "selecting");
  status = waiting_for_choice(cell, dir, 4);
  EXPECT_EQ(status["firings"], 4) << status.dump();

  run.signal(SIGTERM);
  ASSERT_EQ(run.wait(), 0) << run.out() << run.err();
  ASSERT_EQ(recorder.wait(), 0) << recorder.err();
  EXPECT_NE(run.out().find("CHOICE select_deburring (conflict at selecting, not select_drilling)"),
            std::string::npos)
      << run.out();
  // The scripted arm ran DEBURR, then DRILL: one command per choice.
  const std::string device_log = run.err();
  const auto deburr = device_log.find("DEBURR");
  ASSERT_NE(deburr, std::string::npos) << device_log;
  EXPECT_NE(device_log.find("DRILL", deburr), std::string::npos) << device_log;

  // Journaled (the journal was started anew by the reload: both choices came after it).
  const std::string journal = read_all(dir / "cell.journal");
  EXPECT_NE(journal.find(R"("conflict":"selecting","kind":"choice")"), std::string::npos) << journal;
  EXPECT_NE(journal.find(R"("transition":"select_deburring")"), std::string::npos) << journal;
  // Traced and replayed: the record holds the choices, and the replay fires what the cell fired.
  const std::string record = read_all(dir / "run.rec");
  EXPECT_NE(record.find(R"("transition":"select_deburring","type":"choice")"), std::string::npos) << record;
  const auto replay = run_cellnet("replay run.rec", dir);
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("same firing sequence"), std::string::npos) << replay.out;
}

/// A split cell whose `robot` controller holds the external conflict of Fig. 6 and whose `belt` controller runs
/// beside it.
std::string write_split_choice_cell(const std::filesystem::path& dir) {
  write_file(dir, "net.yaml", R"(net: split_choice
arbitration: external
places:
  - {id: selecting, tokens: 1, controller: robot}
  - {id: drilling, controller: robot, action: {device: arm, command: DRILL}}
  - {id: deburring, controller: robot, action: {device: arm, command: DEBURR}}
  - {id: belt_idle, tokens: 1, controller: belt}
  - {id: belt_running, controller: belt, action: {device: belt, command: RUN}}
transitions:
  - {id: select_drilling, in: [selecting], out: [drilling]}
  - {id: select_deburring, in: [selecting], out: [deburring]}
  - {id: drilling_done, in: [drilling], out: [selecting]}
  - {id: deburring_done, in: [deburring], out: [selecting]}
  - {id: belt_start, in: [belt_idle], out: [belt_running]}
  - {id: belt_stop, in: [belt_running], out: [belt_idle], permissive: [belt_off]}
)");
  const std::string cell = "t" + std::to_string(getpid()) + "-splitchoose";
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: arm, plugin: scripted, params: {duration: 0.2}}\n"
                 "  - {name: belt, plugin: scripted, params: {duration: 0.2}}\n");
  return cell;
}

TEST(CliChoose, ASplitCellPassesTheChoiceToTheControllerThatHoldsTheConflict) {
  const auto dir = scratch_dir();
  const std::string cell = write_split_choice_cell(dir);
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  const json status = wait_for_status(cell + ".robot", dir, [](const json& s) { return s["choices"].size() == 1; });
  ASSERT_EQ(status["choices"].size(), 1U) << status.dump() << run.out() << run.err();
  ASSERT_TRUE(eventually([&] { return run_cellnet("status " + cell + ".belt", dir).exit_code == 0; }));

  auto refused = run_cellnet("choose " + cell + " select_drillin", dir);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("split cell '" + cell +
                             "' has no transition 'select_drillin' (did you mean 'select_drilling'?)"),
            std::string::npos)
      << refused.err;
  refused = run_cellnet("choose " + cell + " belt_stop", dir);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("belt: transition 'belt_stop' is not a candidate of a pending choice"),
            std::string::npos)
      << refused.err;
  const auto chose = run_cellnet("choose " + cell + " select_drilling", dir);
  ASSERT_EQ(chose.exit_code, 0) << chose.err;
  EXPECT_EQ(chose.out, cell + " (controller robot): chose select_drilling in the conflict at selecting "
                              "(not select_deburring)\n");
  const json after = wait_for_status(cell + ".robot", dir, [](const json& s) {
    return s["firings"] == 2 && s["choices"].size() == 1;
  });
  EXPECT_EQ(after["firings"], 2) << after.dump();
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
  EXPECT_NE(run.out().find("[robot] CHOICE select_drilling"), std::string::npos) << run.out();
}

}  // namespace
}  // namespace cellnet::test
