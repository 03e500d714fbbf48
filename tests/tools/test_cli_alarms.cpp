// SPDX-License-Identifier: Apache-2.0
// Alarm processing on a whole cell (paper Fig. 19): an alarm the net has a branch for stops nothing; one it has
// none for (or a place's `on_alarm: stop_cell`) stops every device and holds the cell until `cellnet ack`.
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

/// The README's example: a grasp beside a running conveyor; the first GRASP slips (the net grasps again), the
/// first CLOSE jams (`on_alarm: stop_cell`).
std::string write_conveyor_cell(const std::filesystem::path& dir, const std::string& conveyor_duration) {
  write_file(dir, "net.yaml", R"(net: grasp_beside_conveyor
places:
  - {id: idle, tokens: 1}
  - id: grasp
    action: {device: arm, command: GRASP, timeout: 30}
  - id: regrasp
    action: {device: arm, command: GRASP}
  - id: conveying
    action: {device: conveyor, command: RUN, timeout: 600}
  - id: close_gripper
    action: {device: hand, command: CLOSE}
    on_alarm: stop_cell
  - grasped
  - conveyed
transitions:
  - {id: go, in: [idle], out: [grasp, conveying], permissive: [start]}
  - {id: picked, in: [grasp], out: [close_gripper]}
  - {id: slipped, in: [grasp], out: [regrasp], permissive: ["failed:grasp"]}
  - {id: picked_again, in: [regrasp], out: [close_gripper]}
  - {id: closed, in: [close_gripper], out: [grasped]}
  - {id: retry, in: [close_gripper], out: [regrasp], permissive: ["failed:close_gripper"]}
  - {id: conveyed_it, in: [conveying], out: [conveyed]}
)");
  const std::string cell = unique_cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: arm, plugin: scripted, params: {duration: 0.2, fail.GRASP: 1}}\n"
                 "  - {name: hand, plugin: scripted, params: {duration: 0.2, fail.CLOSE: 1, fail_reason.CLOSE: "
                 "\"gripper jammed\"}}\n"
                 "  - {name: conveyor, plugin: scripted, params: {duration: " +
                 conveyor_duration + "}}\nautostart: true\nlimits: {heartbeat_s: 5}\n");
  return cell;
}

TEST(CliAlarms, AnAlarmThatStopsTheCellHoldsItUntilEveryOneIsAcknowledged) {
  const auto dir = scratch_dir();
  const std::string cell = write_conveyor_cell(dir, "600");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "run");
  // The slipped grasp is the net's: the conveyor runs on. The jammed gripper stops every device: the conveyor's
  // RUN fails as "stopped", an alarm no transition handles either.
  json status = wait_for_status(cell, dir, [](const json& s) { return s["held_by_alarms"].size() == 2; });
  ASSERT_EQ(status["held_by_alarms"], json::array({"failed:close_gripper", "failed:conveying"}))
      << status.dump() << run.out();
  EXPECT_EQ(status["marking"]["close_gripper"], 1) << status.dump();
  std::size_t unhandled = 0;
  for (const auto& a : status["alarms"]) {
    if (!a["handled"].get<bool>()) ++unhandled;
    if (a["name"] == "failed:grasp") {
      EXPECT_TRUE(a["handled"].get<bool>()) << status.dump();
    }
  }
  EXPECT_EQ(unhandled, 2U) << status.dump();
  const std::string log = run.out();
  EXPECT_NE(log.find("ALARM failed:grasp (place grasp, reason: scripted failure): the net processes it "
                     "(transition slipped)"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("ALARM failed:close_gripper (place close_gripper, reason: gripper jammed): on_alarm: "
                     "stop_cell of place close_gripper"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("STOP CELL: every device told to stop; nothing fires until `cellnet ack " + cell +
                     " failed:close_gripper`"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("ALARM failed:conveying (place conveying, reason: stopped): no transition of the net handles it"),
            std::string::npos)
      << log;
  const auto text = run_cellnet("status " + cell, dir);
  EXPECT_NE(text.out.find("held: nothing fires until `cellnet ack` of failed:close_gripper, failed:conveying"),
            std::string::npos)
      << text.out;
  // One acknowledged, the cell still holds: the net's `retry` waits.
  ASSERT_EQ(run_cellnet("ack " + cell + " failed:close_gripper", dir).exit_code, 0);
  status = wait_for_status(cell, dir, [](const json& s) { return s["held_by_alarms"].size() == 1; });
  EXPECT_EQ(status["held_by_alarms"], json::array({"failed:conveying"})) << status.dump();
  EXPECT_EQ(status["marking"]["close_gripper"], 1) << status.dump();
  // Both: the cell fires again. The acknowledgement cleared failed:close_gripper, so `retry` does not fire:
  // with `on_alarm: stop_cell` the operator, not the net's branch, processes that alarm.
  ASSERT_EQ(run_cellnet("ack " + cell + " failed:conveying", dir).exit_code, 0);
  status = wait_for_status(cell, dir, [](const json& s) { return s["held_by_alarms"].empty(); });
  EXPECT_TRUE(status["held_by_alarms"].empty()) << status.dump();
  EXPECT_EQ(status["marking"]["close_gripper"], 1) << status.dump();
  EXPECT_EQ(run_cellnet("ack " + cell + " failed:conveying", dir).exit_code, 1) << "no longer raised";
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
}

TEST(CliAlarms, RunUntilIdleAnAlarmThatStopsTheCellExitsThree) {
  const auto dir = scratch_dir();
  write_conveyor_cell(dir, "600");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("STOP CELL: every device told to stop; the run ends (--until-idle)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("summary: unhandled alarm: failed:close_gripper (reason: gripper jammed)"), std::string::npos)
      << r.out;
}

TEST(CliAlarms, OnAlarmNetLeavesAnAlarmWithoutABranchToTheNet) {
  const auto dir = scratch_dir();
  write_conveyor_cell(dir, "0.5");
  std::string net = read_all(dir / "net.yaml");
  net.replace(net.find("on_alarm: stop_cell"), 19, "on_alarm: net");
  net.erase(net.find("  - {id: retry,"), net.find("\n", net.find("  - {id: retry,")) + 1 - net.find("  - {id: retry,"));
  write_file(dir, "net.yaml", net);
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM failed:close_gripper (place close_gripper, reason: gripper jammed): the net processes "
                       "it (on_alarm: net of place close_gripper)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("STOP CELL"), std::string::npos) << r.out;
  // Nothing stopped the conveyor: its RUN ended well.
  EXPECT_NE(r.out.find("final marking: close_gripper conveyed"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cellnet::test
