// SPDX-License-Identifier: Apache-2.0
// A running cell's ROS 2 topics (issue 15 item 4, `ros: {topics: true}`), read and written by a stand-in for a
// ROS 2 node made as ROS 2's Cyclone RMW makes its endpoints, on the loopback-only DDS configuration.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "background_cellnet.hpp"
#include "cellnet/ipc/ros_topics.hpp"
#include "cellnet/sim/world.hpp"
#include "ros2_node.hpp"
#include "run_command.hpp"
#include "split_cells.hpp"

namespace cellnet::test {
namespace {

/// A DDS domain of its own for each test process, so tests run side by side do not see each other's cells.
std::uint32_t ros_domain() { return static_cast<std::uint32_t>(1 + getpid() % 200); }

/// The handover cell as a whole cell that ROS 2 starts (no autostart), whose b's CHECK fails, so it raises an
/// alarm too.
std::string write_ros_cell(const std::filesystem::path& dir, const std::string& name, const std::string& ros) {
  const std::string cell = write_handover_cell(dir, name, "");
  std::string config = read_all(dir / "cell.yaml");
  config.replace(config.find("expect.CHECK: \"pose=1.5,2.5\""), std::strlen("expect.CHECK: \"pose=1.5,2.5\""),
                 "expect.CHECK: \"pose=9,9\"");
  config.replace(config.find("autostart: true\n"), std::strlen("autostart: true\n"), ros);
  write_file(dir, "cell.yaml", config);
  return cell;
}

bool has(const std::vector<bool>& values, bool value) {
  return std::find(values.begin(), values.end(), value) != values.end();
}

TEST(CliRosTopics, ARos2ReaderGetsTheMarkingFiringsAndAlarmsAndOnlyRosWritableSignalsComeIn) {
  const auto dir = scratch_dir();
  const std::string cell = write_ros_cell(dir, unique_cell("rostopics"),
                                          "ros: {topics: true, domain: " + std::to_string(ros_domain()) +
                                              ", ros_writable: [start]}\n");
  sim::remove_world(cell);
  BackgroundCellnet run({"run", "cell.yaml", "--log-commands"}, dir, "run");
  Ros2Node node(ros_domain());
  ASSERT_TRUE(node.ok());
  const std::string a_idle = ipc::ros_marking_topic(cell, "a_idle");
  const std::string b_work = ipc::ros_marking_topic(cell, "b_work");
  const std::string firings = ipc::ros_firings_topic(cell);
  const std::string alarms = ipc::ros_alarms_topic(cell);
  const std::string signal = ipc::ros_signal_topic(cell);
  // The names ROS 2 shows (`/cellnet/t123_rostopics/marking/a_idle`): '-' of the cell name is '_'.
  EXPECT_EQ(a_idle, "rt/cellnet/" + ipc::ros_name_token(cell) + "/marking/a_idle");
  EXPECT_EQ(ipc::ros_name_token(cell).find('-'), std::string::npos);
  node.subscribe_bool(a_idle);
  node.subscribe_bool(b_work);
  node.subscribe_string(firings);
  node.subscribe_string(alarms);
  node.advertise_string(signal);
  ASSERT_TRUE(eventually([&] {
    return node.matched(a_idle) && node.matched(b_work) && node.matched(firings) && node.matched(alarms) &&
           node.matched(signal);
  }, std::chrono::seconds(60))) << "every topic matched a ROS 2 style endpoint\n" << run.out() << run.err();
  ASSERT_TRUE(eventually([&] { return run.out().find("ROS 2 topics under rt/cellnet/") != std::string::npos; }))
      << run.out() << run.err();

  // Refused: a signal not listed, one the net has (a device's) but is not listed, a text that is no NAME=VALUE.
  node.publish(signal, "nosuch=1");
  node.publish(signal, "a.part_present=1");
  node.publish(signal, "start");
  ASSERT_TRUE(eventually([&] {
    return run.out().find("ROS signal 'start' refused: expected NAME=VALUE") != std::string::npos;
  })) << run.out() << run.err();
  EXPECT_NE(run.out().find("ROS signal 'nosuch=1' refused: signal 'nosuch' is not listed in `ros.ros_writable`"),
            std::string::npos) << run.out();
  EXPECT_NE(run.out().find("ROS signal 'a.part_present=1' refused: signal 'a.part_present' is not listed"),
            std::string::npos)
      << run.out();
  EXPECT_TRUE(node.strings(firings).empty()) << "nothing fired before `start`: " << node.strings(firings);

  node.publish(signal, "start=1");
  ASSERT_TRUE(eventually([&] { return node.strings(alarms).find("failed:b_work") != std::string::npos; },
                         std::chrono::seconds(60)))
      << "the alarm came as a JSON line\n" << run.out() << run.err() << node.strings(firings);
  EXPECT_NE(run.out().find("ROS signal start = 1"), std::string::npos) << run.out();
  const std::string& fired = node.strings(firings);
  for (const char* t : {"\"transition\":\"go\"", "\"transition\":\"worked\"", "\"transition\":\"hand_over\""}) {
    EXPECT_NE(fired.find(t), std::string::npos) << t << " in\n" << fired;
  }
  EXPECT_NE(fired.find("\"cell\":\"" + cell + "\""), std::string::npos) << fired;
  EXPECT_NE(node.strings(alarms).find("\"place\":\"b_work\""), std::string::npos) << node.strings(alarms);
  EXPECT_TRUE(eventually([&] { return has(node.bools(a_idle), false); })) << "a_idle emptied by go";
  EXPECT_TRUE(eventually([&] { return has(node.bools(b_work), true); })) << "b_work marked by hand_over";

  // A reader that comes late, transient-local (as `ros2 topic echo` picks for these publishers), gets the
  // marking as it is now.
  const std::string a_done = ipc::ros_marking_topic(cell, "a_done");
  node.subscribe_bool(a_done, true);
  EXPECT_TRUE(eventually([&] { return has(node.bools(a_done), true); })) << "a_done's last value, kept for it";

  run.signal(SIGTERM);
  run.wait();
  sim::remove_world(cell);
}

TEST(CliRosTopics, EachControllerOfASplitCellPublishesItsOwnPlacesAndEventsUnderTheCellsName) {
  const auto dir = scratch_dir();
  const std::string cell = write_ros_cell(dir, unique_cell("rossplit"),
                                          "ros: {topics: true, domain: " + std::to_string(ros_domain()) +
                                              ", ros_writable: [start]}\n");
  sim::remove_world(cell);
  BackgroundCellnet run({"run", "cell.yaml", "--split-by", "controller"}, dir, "run");
  Ros2Node node(ros_domain());
  ASSERT_TRUE(node.ok());
  const std::string a_idle = ipc::ros_marking_topic(cell, "a_idle");  // left's place
  const std::string b_work = ipc::ros_marking_topic(cell, "b_work");  // right's
  const std::string firings = ipc::ros_firings_topic(cell);
  const std::string signal = ipc::ros_signal_topic(cell);
  node.subscribe_bool(a_idle);
  node.subscribe_bool(b_work);
  node.subscribe_string(firings);
  node.advertise_string(signal);
  ASSERT_TRUE(eventually([&] {
    // The signal's writer and the firings' reader wait for both controllers: `start` is left's, and a write
    // made while only right's reader matched would never reach left.
    return node.matched(a_idle) && node.matched(b_work) && node.matched(firings, 2) && node.matched(signal, 2) &&
           run.out().find("[right] ROS 2 topics under") != std::string::npos &&
           run.out().find("[left] ROS 2 topics under") != std::string::npos;
  }, std::chrono::seconds(60))) << run.out() << run.err();
  node.publish(signal, "start=1");
  ASSERT_TRUE(eventually([&] { return has(node.bools(b_work), true); }, std::chrono::seconds(60)))
      << "right's b_work marked after the shared transition\n" << run.out() << run.err();
  EXPECT_TRUE(eventually([&] { return has(node.bools(a_idle), false); }));
  EXPECT_TRUE(eventually([&] {
    const std::string& fired = node.strings(firings);
    return fired.find("\"controller\":\"left\"") != std::string::npos &&
           fired.find("\"controller\":\"right\"") != std::string::npos;
  })) << node.strings(firings);
  EXPECT_NE(run.out().find("[left] ROS signal start = 1"), std::string::npos) << run.out();
  EXPECT_EQ(run.out().find("refused"), std::string::npos) << "right has no `start`: it lets it pass\n" << run.out();
  run.signal(SIGTERM);
  run.wait();
  sim::remove_world(cell);
}

TEST(CliRosTopics, ARosWritableNameThatIsNoExternalSignalIsRefusedWithTheSectionsLine) {
  const auto dir = scratch_dir();
  const std::string cell = write_ros_cell(dir, unique_cell("roswrong"),
                                          "ros: {topics: true, domain: " + std::to_string(ros_domain()) +
                                              ", ros_writable: [start, nosuch, \"done:a_work\"]}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("`ros.ros_writable` names 'nosuch', which is no external signal of net handover"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("names 'done:a_work', which is no external signal of net handover (it is a device status"),
            std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("'start'"), std::string::npos) << r.err;
  const auto bad = run_cellnet("run cell.yaml --until-idle --set ros.topics=maybe", dir);
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("`ros.topics`"), std::string::npos) << bad.err;
  sim::remove_world(cell);
}

}  // namespace
}  // namespace cellnet::test
