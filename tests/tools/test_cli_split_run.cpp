// SPDX-License-Identifier: Apache-2.0
// `cellnet run --split-by controller` (paper Fig. 10, 11): one supervisor process per controller, their shared
// transitions carried out as gate messages over shared-memory rings, with real plugins and real processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "background_cellnet.hpp"
#include "live_cell.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "split_cells.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

TEST(CliSplitRun, CarryingTaskSplitByControllerSendsEveryDeviceTheSameCommandsAsTheWholeCell) {
  expect_split_carrying_cell_does_what_the_whole_does("carry", "");
}

TEST(CliSplitRun, SharedTransitionSignalAndVariableCrossTheControllersProcesses) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("handover"), "");
  const auto r = run_cellnet("run cell.yaml --until-idle --split-by controller --log-commands", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("left: cell " + cell + ".left, devices: a"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("right: cell " + cell + ".right, devices: b"), std::string::npos) << r.out;
  // b's CHECK ended well: it read a's value through the shared table, and the net ran to its end (right fires
  // offer, take, reset of the handshake and its own `checked`).
  EXPECT_NE(r.out.find("[right] command 1 to b: CHECK (place b_work)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary: cell " + cell + ".right, 4 firings, commands: b 1, alarms: 0"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("final marking: b_done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exit codes: left 0 right 0"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

TEST(CliSplitRun, EachControllerAnswersStatusAsCellDotControllerAndSendsAReloadToTheSplitCell) {
  const auto dir = scratch_dir();
  // b's CHECK takes long, so the cell is still busy while the test looks at it.
  const std::string cell = write_handover_cell(dir, unique_cell("splitstatus"), ", duration.CHECK: 60");
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  json status;
  ASSERT_TRUE(eventually([&] {
    const auto s = run_cellnet("status " + cell + ".right --json", dir);
    if (s.exit_code != 0) return false;
    status = json::parse(s.out);
    return status["marking"].value("b_work", 0) == 1;
  })) << run.out() << run.err();
  EXPECT_EQ(status["cell"], cell + ".right");
  EXPECT_EQ(status["split"]["cell"], cell);
  EXPECT_EQ(status["split"]["controller"], "right");
  EXPECT_EQ(status["split"]["idle"], false) << "its CHECK runs";
  EXPECT_GT(status["split"]["gates_received"].get<int>(), 0);
  const auto left = run_cellnet("status " + cell + ".left --json", dir);
  ASSERT_EQ(left.exit_code, 0) << left.err;
  EXPECT_EQ(json::parse(left.out)["split"]["controller"], "left");
  const auto reload = run_cellnet("reload " + cell + ".left net.yaml", dir);
  EXPECT_NE(reload.exit_code, 0);
  EXPECT_NE(reload.err.find("reload the split cell (`cellnet reload " + cell + " NET`)"), std::string::npos)
      << reload.err;
  EXPECT_EQ(run_cellnet("status " + cell + ".nobody", dir).exit_code, 5);
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
  EXPECT_NE(run.out().find("stopping on request"), std::string::npos) << run.out();
  EXPECT_FALSE(cell_socket_exists(cell + ".left")) << "every controller stopped with the launcher";
  EXPECT_FALSE(cell_socket_exists(cell + ".right"));
  sim::remove_world(cell);
}

TEST(CliSplitRun, TheSplitCellsOwnNameTakesOperatorSignalsForEveryController) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("splitops"), ", duration.CHECK: 60");
  std::string config = read_all(dir / "cell.yaml");
  config.erase(config.find("autostart: true\n"), 16);  // the operator starts it
  write_file(dir, "cell.yaml", config);
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  ASSERT_TRUE(eventually([&] {
    return cell_socket_exists(cell) && run_cellnet("status " + cell + ".left", dir).exit_code == 0 &&
           run_cellnet("status " + cell + ".right", dir).exit_code == 0;
  })) << run.out() << run.err();
  // `start` is left's signal: the split cell passes it to every controller, and the one whose net has it takes it.
  const auto start = run_cellnet("signal " + cell + " start=1", dir);
  EXPECT_EQ(start.exit_code, 0) << start.out << start.err;
  ASSERT_TRUE(eventually([&] {
    const auto s = run_cellnet("status " + cell + ".right --json", dir);
    return s.exit_code == 0 && json::parse(s.out)["marking"].value("b_work", 0) == 1;
  })) << run.out() << run.err();
  // A signal no controller has is refused, with each controller's reason.
  const auto unknown = run_cellnet("signal " + cell + " no_such=1", dir);
  EXPECT_EQ(unknown.exit_code, 1) << unknown.out << unknown.err;
  EXPECT_NE(unknown.err.find("left: "), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("right: "), std::string::npos) << unknown.err;
  const auto status = run_cellnet("status " + cell, dir);
  EXPECT_EQ(status.exit_code, 1) << status.out << status.err;
  EXPECT_NE(status.err.find("ask one of them: " + cell + ".left, " + cell + ".right"), std::string::npos) << status.err;
  // The emergency stop reaches every controller: b's long CHECK is stopped, which fails it (an alarm this net
  // does not handle: the whole split cell holds until it is acknowledged).
  const auto estop = run_cellnet("signal " + cell + " estop=1", dir);
  EXPECT_EQ(estop.exit_code, 0) << estop.out << estop.err;
  EXPECT_TRUE(eventually([&] {
    const std::string out = run.out();
    return out.find("[left] EMERGENCY STOP (operator)") != std::string::npos &&
           out.find("[right] EMERGENCY STOP (operator)") != std::string::npos &&
           out.find("[left] STOP CELL: controller right raised unhandled alarm failed:b_work") != std::string::npos;
  })) << run.out();
  const auto ack = run_cellnet("ack " + cell + " failed:b_work", dir);
  EXPECT_EQ(ack.exit_code, 0) << ack.out << ack.err;
  for (const char* part : {".left", ".right"}) {
    const auto s = run_cellnet("status " + cell + part + " --json", dir);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_TRUE(json::parse(s.out)["held_by_alarms"].empty()) << part << " " << s.out;
  }
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
  EXPECT_NE(run.out().find("exit codes: left 0 right 0"), std::string::npos) << run.out();
  EXPECT_FALSE(cell_socket_exists(cell));
  sim::remove_world(cell);
}

TEST(CliSplitRun, ControllersOfAKilledLauncherStopInOrder) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("splitorphan"), ", duration.CHECK: 60");
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  ASSERT_TRUE(eventually([&] {
    const auto s = run_cellnet("status " + cell + ".right --json", dir);
    return s.exit_code == 0 && json::parse(s.out)["marking"].value("b_work", 0) == 1;
  })) << run.out() << run.err();
  run.signal(SIGKILL);
  EXPECT_EQ(run.wait(), 128 + SIGKILL);
  EXPECT_TRUE(eventually([&] { return !cell_socket_exists(cell + ".left") && !cell_socket_exists(cell + ".right"); }))
      << run.out();
  EXPECT_NE(run.out().find("[right] the split cell's launcher (process " + std::to_string(run.pid()) + ") is gone"),
            std::string::npos)
      << run.out();
  // What the killed launcher held stays behind, as after any crash; the next run replaces it.
  ipc::CellSegment::remove(ipc::segment_name(cell));
  std::filesystem::remove(ipc::control_socket_path(ipc::segment_name(cell)));  // else `cellnet list` shows it stale
  ipc::ShmGateTransport::remove_board(cell);
  sim::remove_world(cell);
}

TEST(CliSplitRun, AnUnhandledAlarmInOneControllerStopsTheSplitCellWithThree) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("splitalarm"), ", fail.CHECK: 1");
  const auto r = run_cellnet("run cell.yaml --until-idle --split-by controller", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("[right] ALARM failed:b_work"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exit codes: left 0 right 3"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

// Two controllers that run at once, each with a long command; right's CHECK times out after 1 s, an alarm no
// transition handles.
std::string write_two_robot_cell(const std::filesystem::path& dir, const std::string& cell) {
  write_file(dir, "net.yaml", R"(net: two_robots
places:
  - {id: a_idle, tokens: 1, controller: left}
  - {id: a_work, controller: left, action: {device: a, command: WORK}}
  - {id: a_done, controller: left}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_work, controller: right, action: {device: b, command: CHECK, timeout: 1}}
  - {id: b_done, controller: right}
transitions:
  - {id: a_go, in: [a_idle], out: [a_work], permissive: [start]}
  - {id: a_end, in: [a_work], out: [a_done]}
  - {id: b_go, in: [b_idle], out: [b_work], permissive: [start]}
  - {id: b_end, in: [b_work], out: [b_done]}
)");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: a, plugin: scripted, params: {duration: 60}}\n"
                 "  - {name: b, plugin: scripted, params: {duration: 60}}\n"
                 "autostart: true\nlimits: {heartbeat_s: 5}\n");
  return cell;
}

TEST(CliSplitRun, AnUnhandledTimeoutInOneControllerStopsTheDevicesOfEveryController) {
  const auto dir = scratch_dir();
  const std::string cell = write_two_robot_cell(dir, unique_cell("splitstop"));
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  // Paper Fig. 19: the alarm goes up, and every active controller is stopped: a's WORK in the other controller
  // too, which its scripted device fails as "stopped".
  ASSERT_TRUE(eventually(
      [&] {
        const std::string out = run.out();
        return out.find("[left] ALARM failed:a_work (place a_work, reason: stopped)") != std::string::npos &&
               out.find("[right] ALARM failed:b_work (place b_work, reason: stopped)") != std::string::npos;
      },
      std::chrono::seconds(60)))
      << run.out() << run.err();
  const std::string out = run.out();
  EXPECT_NE(out.find("[right] ALARM timeout:b_work (place b_work): no transition of the net handles it"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("controller right raised unhandled alarm timeout:b_work: every controller's devices told "
                     "to stop"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("[left] STOP CELL: controller right raised unhandled alarm timeout:b_work"), std::string::npos)
      << out;
  // Without --until-idle the cell holds (nothing fires) until the operator acknowledges, through the split cell's
  // name, every alarm that stopped it.
  auto left = wait_for_status(cell + ".left", dir, [](const json& s) { return s["held_by_alarms"].size() == 3; });
  EXPECT_EQ(left["held_by_alarms"].size(), 3U) << left.dump();
  EXPECT_EQ(left["marking"]["a_work"], 1) << "nothing fired: " << left.dump();
  for (const char* alarm : {"timeout:b_work", "failed:b_work", "failed:a_work"}) {
    const auto ack = run_cellnet("ack " + cell + " " + alarm, dir);
    EXPECT_EQ(ack.exit_code, 0) << alarm << ack.err;
  }
  left = wait_for_status(cell + ".left", dir, [](const json& s) { return s["held_by_alarms"].empty(); });
  EXPECT_TRUE(left["held_by_alarms"].empty()) << left.dump();
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
  sim::remove_world(cell);
}

TEST(CliSplitRun, AnUnhandledTimeoutRunUntilIdleStopsEveryControllerAndExitsThree) {
  const auto dir = scratch_dir();
  const std::string cell = write_two_robot_cell(dir, unique_cell("splitstop3"));
  const auto r = run_cellnet("run cell.yaml --until-idle --split-by controller", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("[left] STOP CELL: controller right raised unhandled alarm timeout:b_work"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("summary: unhandled alarm: timeout:b_work"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

/// The process of cell `name` as `cellnet list --json` gives it (0 when it is not listed).
pid_t pid_of(const std::string& name, const std::filesystem::path& dir) {
  const auto listed = run_cellnet("list --json", dir);
  const json cells = json::parse(listed.out, nullptr, false);
  if (!cells.is_array()) return 0;
  for (const auto& c : cells) {
    if (c.value("name", "") == name && c["pid"].is_number()) return c["pid"].get<pid_t>();
  }
  return 0;
}

TEST(CliSplitRun, AControllerKilledEndsTheSplitCellWhichResumesEveryControllerFromItsOwnJournal) {
  const auto dir = scratch_dir();
  const std::string cell = write_retrying_handover_cell(dir, unique_cell("splitresume"));
  BackgroundCellnet launcher({"run", "cell.yaml", "--split-by", "controller", "--log-commands"}, dir, "launcher");
  ASSERT_TRUE(eventually([&] { return launcher.out().find("[left] command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << launcher.out() << launcher.err();
  const pid_t left = pid_of(cell + ".left", dir);
  ASSERT_GT(left, 0);
  ::kill(left, SIGKILL);
  EXPECT_EQ(launcher.wait(std::chrono::seconds(120)), 3) << launcher.out() << launcher.err();
  EXPECT_NE(launcher.out().find("left: cell " + cell + ".left, devices: a, journal "), std::string::npos) << launcher.out();
  const auto resumed = run_cellnet("run cell.yaml --split-by controller --resume --until-idle --log-commands", dir);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resuming every controller from its own journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("[left] resumed from journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("[right] resumed from journal"), std::string::npos) << resumed.out;
  // WORK's device died with its controller: command 1 fails, the net's branch makes command 2; nothing twice.
  EXPECT_NE(resumed.out.find("cannot say what became of command 1: it fails"), std::string::npos) << resumed.out;
  const std::string both = launcher.out() + resumed.out;
  EXPECT_EQ(occurrences(both, "command 1 to a: WORK"), 1U) << both;
  EXPECT_EQ(occurrences(both, "command 2 to a: WORK"), 1U) << both;
  EXPECT_EQ(occurrences(both, "command 1 to b: CHECK"), 1U) << both;
  EXPECT_NE(resumed.out.find("final marking: b_done"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("exit codes: left 0 right 0"), std::string::npos) << resumed.out;
  sim::remove_world(cell);
}

/// The retrying handover cell's task, killed in a run that logged `first` and resumed in one that logged
/// `resumed`, ended with every command made once: WORK's command 1 not again (a fresh device cannot say what
/// became of it: it fails, and the net's branch makes command 2), b's check once.
void expect_resumed_task_done_with_each_command_once(const std::string& first, const std::string& resumed) {
  const std::string both = first + resumed;
  EXPECT_EQ(occurrences(both, "command 1 to a: WORK"), 1U) << both;
  EXPECT_LE(occurrences(both, "command 2 to a: WORK"), 1U) << both;
  EXPECT_EQ(both.find("command 3 to a"), std::string::npos) << both;
  EXPECT_EQ(occurrences(both, "command 1 to b: CHECK"), 1U) << both;
  EXPECT_EQ(both.find("command 2 to b"), std::string::npos) << both;
  EXPECT_NE(resumed.find("final marking: b_done"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("exit codes: left 0 right 0"), std::string::npos) << resumed;
}

/// The handover cell (write_handover_cell) with `journal: cell.journal`: each part journals in cell.PART.journal.
std::string write_journaled_handover_cell(const std::filesystem::path& dir, const std::string& tag) {
  const std::string cell = write_handover_cell(dir, unique_cell(tag), "");
  write_file(dir, "cell.yaml", read_all(dir / "cell.yaml") + "journal: cell.journal\n");
  return cell;
}

TEST(CliSplitRun, AKilledLauncherStartedAgainWithResumeOrFreshResumesEveryControllerFromItsOwnJournal) {
  const auto dir = scratch_dir();
  const std::string cell = write_retrying_handover_cell(dir, unique_cell("splitrof"));
  BackgroundCellnet launcher({"run", "cell.yaml", "--split-by", "controller", "--log-commands"}, dir, "launcher");
  // Both controllers up, each with a journal to resume from: on a loaded machine left can be at WORK before
  // right has started (a part with no journal is refused by --resume, a case this test is not about).
  const auto journaled = [&](const char* part) {
    std::error_code ec;
    return std::filesystem::file_size(dir / ("cell." + std::string(part) + ".journal"), ec) > 0 && !ec;
  };
  ASSERT_TRUE(eventually([&] {
    return launcher.out().find("[left] command 1 to a: WORK") != std::string::npos &&
           launcher.out().find("[right] cell '") != std::string::npos && journaled("left") && journaled("right");
  }, std::chrono::seconds(90))) << launcher.out() << launcher.err();
  launcher.signal(SIGKILL);
  EXPECT_EQ(launcher.wait(), 128 + SIGKILL);
  // Its controllers see it gone and stop; a split cell writes only its parts' journals, never cell.journal.
  ASSERT_TRUE(eventually([&] { return !cell_socket_exists(cell + ".left") && !cell_socket_exists(cell + ".right"); }))
      << launcher.out();
  EXPECT_FALSE(std::filesystem::exists(dir / "cell.journal"));
  ASSERT_GT(std::filesystem::file_size(dir / "cell.left.journal"), 0U);
  const auto resumed =
      run_cellnet("run cell.yaml --split-by controller --resume-or-fresh --until-idle --log-commands", dir);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resuming every controller from its own journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("[left] resumed from journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("[right] resumed from journal"), std::string::npos) << resumed.out;
  expect_resumed_task_done_with_each_command_once(launcher.out(), resumed.out);
  // Started again on the finished cell's journals, it resumes (at the end: nothing left to do) rather than
  // starting the task over.
  const auto again = run_cellnet("run cell.yaml --split-by controller --resume-or-fresh --until-idle --log-commands", dir);
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("resuming every controller from its own journal"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("command 1 to b"), std::string::npos) << again.out;
  sim::remove_world(cell);
}

/// True when the journal of controller `part` of the cell in `dir` (journal: cell.journal) holds records.
bool part_journaled(const std::filesystem::path& dir, const std::string& part) {
  std::error_code ec;
  return std::filesystem::file_size(dir / ("cell." + part + ".journal"), ec) > 0 && !ec;
}

TEST(CliSplitRun, AKilledLauncherStartedAgainWithResumeOrFreshStartsAControllerWithNoJournalFreshAndResumesTheOther) {
  const auto dir = scratch_dir();
  const std::string cell = write_retrying_handover_cell(dir, unique_cell("splitrofnone"));
  // a's WORK outlasts the first run: right cannot fire before it ends (hand_over waits for a_ready), so all it
  // did was start; its journal removed below, it is a controller that never started.
  BackgroundCellnet launcher({"run", "cell.yaml", "--split-by", "controller", "--log-commands", "--set",
                              "devices.a.params.duration=600"},
                             dir, "launcher");
  ASSERT_TRUE(eventually([&] {
    return launcher.out().find("[left] command 1 to a: WORK") != std::string::npos && part_journaled(dir, "left") &&
           part_journaled(dir, "right");
  }, std::chrono::seconds(90))) << launcher.out() << launcher.err();
  launcher.signal(SIGKILL);
  EXPECT_EQ(launcher.wait(), 128 + SIGKILL);
  ASSERT_TRUE(eventually([&] { return !cell_socket_exists(cell + ".left") && !cell_socket_exists(cell + ".right"); }))
      << launcher.out();
  std::filesystem::remove(dir / "cell.right.journal");
  const auto resumed =
      run_cellnet("run cell.yaml --split-by controller --resume-or-fresh --until-idle --log-commands", dir);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resuming from their own journals: left; starting fresh (no journal): right"),
            std::string::npos)
      << resumed.out;
  EXPECT_NE(resumed.out.find("[left] resumed from journal"), std::string::npos) << resumed.out;
  EXPECT_EQ(resumed.out.find("[right] resumed from journal"), std::string::npos) << resumed.out;
  expect_resumed_task_done_with_each_command_once(launcher.out(), resumed.out);
  EXPECT_TRUE(part_journaled(dir, "right"));
  sim::remove_world(cell);
}

TEST(CliSplitRun, ResumeOrFreshRefusesAControllerWithNoJournalWhoseGatesTheOthersJournalShows) {
  const auto dir = scratch_dir();
  const std::string cell = write_journaled_handover_cell(dir, "splitroflost");
  const auto first = run_cellnet("run cell.yaml --split-by controller --until-idle", dir);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  // right ran (the shared transition took its b_idle) and then lost its journal: started fresh it would check
  // again, so the cell is refused rather than started.
  std::filesystem::remove(dir / "cell.right.journal");
  const auto r = run_cellnet("run cell.yaml --split-by controller --resume-or-fresh --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml: error: controller 'right' has no journal to resume from (cell.right.journal), "
                       "but left's journal shows its gate '"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("command 1 to b"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

TEST(CliSplitRun, AControllerKilledAfterASplitReloadResumesTheReloadedNetInEveryController) {
  const auto dir = scratch_dir();
  const std::string cell = write_retrying_handover_cell(dir, unique_cell("splitreres"));
  write_file(dir, "renamed.yaml", replaced(replaced(read_all(dir / "net.yaml"), "b_done", "b_finished"), "checked",
                                           "checked_again"));
  // WORK outlasts the reload (seconds under the sanitizers on a loaded machine), so the kill comes while it runs;
  // the resumed run's WORK is the short one.
  const std::string config = read_all(dir / "cell.yaml");
  write_file(dir, "cell.yaml", replaced(config, "duration: 5,", "duration: 120,"));
  BackgroundCellnet launcher({"run", "cell.yaml", "--split-by", "controller", "--log-commands"}, dir, "launcher");
  ASSERT_TRUE(eventually([&] { return launcher.out().find("[left] command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << launcher.out() << launcher.err();
  // (--force: the net ends in a dead marking, which the analysis of a reload refuses otherwise.)
  const auto reloaded = run_cellnet("reload " + cell + " renamed.yaml --force", dir);
  ASSERT_EQ(reloaded.exit_code, 0) << reloaded.out << reloaded.err << launcher.out();
  ASSERT_NE(launcher.out().find("[right] RELOAD generation 1"), std::string::npos) << launcher.out();
  const pid_t left = pid_of(cell + ".left", dir);
  ASSERT_GT(left, 0);
  ::kill(left, SIGKILL);
  EXPECT_EQ(launcher.wait(std::chrono::seconds(120)), 3) << launcher.out() << launcher.err();
  write_file(dir, "cell.yaml", config);
  const auto resumed =
      run_cellnet("run cell.yaml --split-by controller --resume --until-idle --log-commands --log-level trace", dir);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  const std::string renamed = (std::filesystem::absolute(dir) / "renamed.yaml").lexically_normal().string();
  EXPECT_NE(resumed.out.find("resuming net " + renamed + ", the one the part journals were written for"),
            std::string::npos)
      << resumed.out;
  EXPECT_NE(resumed.out.find("[left] resumed from journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("[right] resumed from journal"), std::string::npos) << resumed.out;
  // The reloaded net runs on: its renamed transition fires and its renamed place ends marked.
  EXPECT_NE(resumed.out.find("[right] fire checked_again"), std::string::npos) << resumed.out;
  EXPECT_TRUE(std::regex_search(resumed.out, std::regex("final marking: [^\\n]*b_finished"))) << resumed.out;
  EXPECT_EQ(resumed.out.find("b_done"), std::string::npos) << resumed.out;
  const std::string both = launcher.out() + resumed.out;
  EXPECT_EQ(occurrences(both, "command 1 to a: WORK"), 1U) << both;
  EXPECT_EQ(occurrences(both, "command 1 to b: CHECK"), 1U) << both;
  EXPECT_NE(resumed.out.find("exit codes: left 0 right 0"), std::string::npos) << resumed.out;
  sim::remove_world(cell);
}

TEST(CliSplitRun, AReloadGivingTheMutexPlaceToTheOtherControllerKeepsTheValueEachNextHolderReads) {
  const auto dir = scratch_dir();
  const std::string cell = write_mutex_round_trip_cell(dir, unique_cell("splitmutex"));
  write_file(dir, "moved.yaml", replaced(read_all(dir / "net.yaml"), "mutex: true, controller: left",
                                         "mutex: true, controller: right"));
  BackgroundCellnet launcher({"run", "cell.yaml", "--split-by", "controller", "--until-idle", "--log-commands"}, dir,
                             "launcher");
  ASSERT_TRUE(eventually([&] { return launcher.out().find("[left] command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << launcher.out() << launcher.err();
  // Mid-run, while a holds m and its WORK (long enough to outlast the reload under the sanitizers on a loaded
  // machine) has written pose: m becomes right's (the controllers keep their order, which the first place of each
  // gives).
  const auto reloaded = run_cellnet("reload " + cell + " moved.yaml --force", dir);
  ASSERT_EQ(reloaded.exit_code, 0) << reloaded.out << reloaded.err << launcher.out();
  const auto right = wait_for_status(cell + ".right", dir, [](const json&) { return true; });
  ASSERT_EQ(right["marking"].value("b_check", 0) + right["marking"].value("b_done", 0), 0)
      << "the reload came after b took m: " << right.dump() << launcher.out();
  EXPECT_EQ(launcher.wait(std::chrono::seconds(180)), 0) << launcher.out() << launcher.err();
  const std::string log = launcher.out();
  EXPECT_NE(log.find("[left] RELOAD generation 1"), std::string::npos) << log;
  EXPECT_NE(log.find("[right] RELOAD generation 1"), std::string::npos) << log;
  // Both take m after the swap and each reads what the last holder wrote (a failed expect fails the command).
  EXPECT_NE(log.find("command 1 to b: CHECK"), std::string::npos) << log;
  EXPECT_NE(log.find("command 2 to a: VERIFY"), std::string::npos) << log;
  EXPECT_EQ(log.find("ALARM failed:"), std::string::npos) << log << launcher.err();
  EXPECT_TRUE(std::regex_search(log, std::regex("final marking: [^\\n]*a_end"))) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("final marking: [^\\n]*b_done"))) << log;
  sim::remove_world(cell);
}

TEST(CliSplitRun, ResumeOrFreshStartsASplitCellFreshWhenNoPartJournalHoldsRecords) {
  const auto dir = scratch_dir();
  const std::string cell = write_journaled_handover_cell(dir, "splitfresh");
  const auto r = run_cellnet("run cell.yaml --split-by controller --resume-or-fresh --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("resuming every controller"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: b_done"), std::string::npos) << r.out;
  EXPECT_GT(std::filesystem::file_size(dir / "cell.right.journal"), 0U);
  sim::remove_world(cell);
}

TEST(CliSplitRun, CarryingTaskSplitByControllerReloadsWhileItRunsAndARefusalByOneControllerSwapsNone) {
  expect_split_carrying_cell_reloads_while_it_runs("reload", "");
}

TEST(CliSplitRun, AReloadOfTheSplitCellSwapsEveryControllerOrIsRefusedWithEachReason) {
  expect_split_handover_cell_reloads_while_it_runs("splitreload", "");
}

TEST(CliSplitRun, DevicesInTheirOwnProcessesServeTheirControllersAndCrossTheSharedVariableUnderTheLauncher) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("splitprocess"), "");
  // Both devices in processes of their own: a's writes the shared variable, b's checks the value it reads.
  std::string config = read_all(dir / "cell.yaml");
  config = replaced(config, "{name: a, plugin: scripted,", "{name: a, plugin: scripted, mode: process,");
  config = replaced(config, "{name: b, plugin: scripted,", "{name: b, plugin: scripted, mode: process,");
  write_file(dir, "cell.yaml", config);
  const auto r = run_cellnet("run cell.yaml --split-by controller --until-idle --log-commands", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[left] device a started as process "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[right] device b started as process "), std::string::npos) << r.out;
  EXPECT_EQ(occurrences(r.out, "command 1 to a: WORK"), 1U) << r.out;
  EXPECT_EQ(occurrences(r.out, "command 1 to b: CHECK"), 1U) << r.out;
  EXPECT_EQ(r.out.find("failed:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: b_done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exit codes: left 0 right 0"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

TEST(CliSplitRun, WhatASplitCellCannotRunIsRefusedWithItsLine) {
  const auto dir = scratch_dir();
  write_handover_cell(dir, unique_cell("splitrefused"), "");
  // One device commanded by two controllers.
  std::string net = read_all(dir / "net.yaml");
  net.replace(net.find("device: b, command: CHECK"), 9, "device: a");
  write_file(dir, "net.yaml", net);
  auto r = run_cellnet("run cell.yaml --until-idle --split-by controller", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("net.yaml:8:5: error: device 'a' serves controllers 'left' and 'right'"), std::string::npos) << r.err;
  r = run_cellnet("run cell.yaml --split-by robot", dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
}

}  // namespace
}  // namespace cellnet::test
