// SPDX-License-Identifier: Apache-2.0
// Shared variables in a running cell (paper Fig. 18) and the mobile robot plugin in the carrying cell, with
// real plugins, real shared memory and, in process mode, real device processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/mobile/path_planner.hpp"
#include "cellnet/sim/world.hpp"
#include "background_cellnet.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

std::string unique_cell(const std::string& what) {
  return "t" + std::to_string(getpid()) + "-" + what;
}

// Device a takes the mutex and writes; b's write while a holds it is refused (b's WRITE fails); b reads a's
// value; once V has put the token back, a's own write is refused too.
const char* const MUTEX_NET = R"(net: shared_pose
places:
  - {id: idle, tokens: 1}
  - {id: pose_free, tokens: 1, mutex: true}
  - id: a_write
    action: {device: a, command: WRITE}
  - a_holds
  - id: b_try
    action: {device: b, command: WRITE}
  - id: b_check
    action: {device: b, command: CHECK}
  - id: a_late
    action: {device: a, command: WRITE}
  - finished
transitions:
  - {id: p, in: [idle, pose_free], out: [a_write]}
  - {id: written, in: [a_write], out: [a_holds, b_try]}
  - {id: refused_then_v, in: [b_try, a_holds], out: [pose_free, b_check], permissive: ["failed:b_try"]}
  - {id: checked, in: [b_check], out: [a_late]}
  - {id: late_refused, in: [a_late], out: [finished], permissive: ["failed:a_late"]}
variables:
  - {name: pose, doubles: 2, mutex: pose_free}
)";

std::string write_mutex_cell(const std::filesystem::path& dir, const std::string& cell,
                             const std::string& mode) {
  write_file(dir, "net.yaml", MUTEX_NET);
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: a, plugin: scripted, mode: " +
                 mode +
                 ", params: {duration: 0.05, write.WRITE: \"pose=1.5,2.5\"}}\n"
                 "  - {name: b, plugin: scripted, mode: " +
                 mode +
                 ", params: {duration: 0.05, write.WRITE: \"pose=9,9\", "
                 "expect.CHECK: \"pose=1.5,2.5\"}}\n"
                 "autostart: true\n");
  return cell;
}

void expect_mutex_run(const CommandResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // a_write done, b_try failed (refused), b_check done (a's value), a_late failed (refused after V).
  EXPECT_NE(r.out.find("5 firings, commands: a 2, b 2, alarms: 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: pose_free finished"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("summary: shared variable pose: 2 writes refused"), std::string::npos) << r.out;
}

TEST(SharedVariables, OnlyTheHolderOfTheMutexPlaceWritesAndOtherWritesAreRefusedAndCounted) {
  const auto dir = scratch_dir();
  write_mutex_cell(dir, unique_cell("svin"), "in_process");
  expect_mutex_run(run_cellnet("run cell.yaml --until-idle", dir));
}

TEST(SharedVariables, MutexArbitratesBetweenDeviceProcesses) {
  const auto dir = scratch_dir();
  write_mutex_cell(dir, unique_cell("svproc"), "process");
  expect_mutex_run(run_cellnet("run cell.yaml --until-idle", dir));
}

TEST(SharedVariables, WriterThatIsNotADeviceOfTheCellIsRefusedWithItsLine) {
  const auto dir = scratch_dir();
  write_file(dir, "net.yaml",
             "net: w\nplaces:\n  - {id: idle, tokens: 1}\n  - done\ntransitions:\n"
             "  - {id: go, in: [idle], out: [done], permissive: [start]}\nvariables:\n"
             "  - {name: part_pose, doubles: 4, writer: camera}\n");
  write_file(dir, "cell.yaml", "cell: " + unique_cell("svwriter") + "\nnet: net.yaml\ndevices: []\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("net.yaml:8:5: error: shared variable 'part_pose' names writer device 'camera'"),
            std::string::npos)
      << r.err;
}

#ifdef CELLNET_SANITIZED
// The sanitizers slow the simulated devices a few times: on the shipped cell clock (10 times real time) the
// arm would still be moving when the net expects it home.
const std::string SLOW_BUILD_SETS = " --set world.time_scale=4";
#else
const std::string SLOW_BUILD_SETS;
#endif

/// Runs configs/carrying-sim.yaml with extra --set overrides; the world is left for the test to inspect.
CommandResult run_carrying(const std::string& cell, const std::string& sets) {
  return run_cellnet("run " + source_path("configs/carrying-sim.yaml") + " --until-idle --set cell=" + cell +
                         " " + sets + SLOW_BUILD_SETS,
                     scratch_dir());
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Runs the carrying cell with the radio of the device of `role` (a `role: ...` text of the config) silent for
// `window` ("START_S,DURATION_S" of its cell clock).
CommandResult run_with_radio_dropout(const std::string& role, const std::string& window,
                                     const std::string& cell, const std::string& sets) {
  std::string config = read_all(source_path("configs/carrying-sim.yaml"));
  const auto at = config.find(role);
  EXPECT_NE(at, std::string::npos) << role;
  if (at == std::string::npos) return {};
  config.insert(at + role.size(), ", fault.radio_dropout: \"" + window + "\"");
  config.replace(config.find("../nets/"), 8, source_path("nets/"));
  const auto dir = scratch_dir();
  write_file(dir, "dropout.yaml", config);
  return run_cellnet("run dropout.yaml --until-idle --set cell=" + cell + " " + sets + SLOW_BUILD_SETS, dir);
}

TEST(CarryingSim, TheMobileRobotDeliversEveryPartAndTheNetReturnsToRest) {
  const std::string cell = unique_cell("carry");
  const auto r = run_carrying(cell, "--set world.parts=5");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("summary: 5 parts delivered ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alarms: 0,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: arm_idle mobile_idle avoidance_idle to_station/subgoal_free "
                       "to_station/location_free to_station/map_idle"),
            std::string::npos)
      << r.out << r.err;
  EXPECT_EQ(count_of(r.err, "part unloaded at the depository"), 5U) << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto state = world.snapshot();
  EXPECT_EQ(state.delivered, 5U);
  EXPECT_EQ(state.part_count, 5U);
  for (std::uint32_t i = 0; i < state.part_count; ++i)
    EXPECT_EQ(state.parts[i].state, sim::PartState::DELIVERED);
  // Back home at the end of the task.
  EXPECT_LT(std::hypot(state.mobile.x_mm, state.mobile.y_mm), 100.0);
  sim::remove_world(cell);
}

// The same cell with an articulated arm (paper Fig. 16) behind the arm's programs and positions.
class CarryingSimArticulated : public ::testing::TestWithParam<const char*> {};

TEST_P(CarryingSimArticulated, TheArticulatedArmLoadsEveryPartAndTheMobileRobotDeliversThem) {
  const std::string cell = unique_cell(std::string("carry") + GetParam());
  const auto r = run_carrying(cell, std::string("--set devices.arm.params.model=") + GetParam());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("summary: 3 parts delivered ("), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("alarms: 0,"), std::string::npos) << r.out;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto state = world.snapshot();
  EXPECT_EQ(state.delivered, 3U);
  sim::remove_world(cell);
}

INSTANTIATE_TEST_SUITE_P(Presets, CarryingSimArticulated, ::testing::Values("puma560", "kr6_r900"));

/// What a run of `cellnet ARGS` in `dir` printed (stdout) and what `cellnet trace CELL --json` saw of it; the run
/// and the tracer must end 0 (a failure of the caller otherwise: check HasFailure()).
std::pair<std::string, std::string> run_traced(const std::vector<std::string>& args, const std::filesystem::path& dir,
                                               const std::string& cell) {
  BackgroundCellnet run(args, dir, "cell");
  const bool up = eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }, std::chrono::seconds(60));
  EXPECT_TRUE(up) << run.err();
  if (!up) return {};
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  const int run_rc = run.wait(std::chrono::seconds(300));
  const int trace_rc = tracer.wait(std::chrono::seconds(60));
  EXPECT_EQ(run_rc, 0) << run.out() << run.err();
  EXPECT_EQ(trace_rc, 0) << tracer.err();
  return {run.out(), tracer.out()};
}

// The robot steers by its own estimate (paper section 4.3): the trace carries the estimate and its uncertainty,
// and at the end the estimate the robot keeps is within the bound of where the world has it.
TEST(CarryingSim, TheMobileRobotDrivesOnItsEstimateAndTracesItAndItsUncertainty) {
  const std::string cell = unique_cell("carryest");
  const auto dir = scratch_dir();
  std::vector<std::string> args{"run", source_path("configs/carrying-sim.yaml"), "--until-idle", "--set",
                                "cell=" + cell, "--set", "world.seed=3"};
  if (!SLOW_BUILD_SETS.empty()) args.insert(args.end(), {"--set", "world.time_scale=4"});
  const auto [run_out, trace_out] = run_traced(args, dir, cell);
  if (HasFailure()) return;
  EXPECT_NE(run_out.find("summary: 3 parts delivered ("), std::string::npos) << run_out;
  std::size_t estimates = 0;
  double worst_sigma = 0;
  std::istringstream lines(trace_out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const auto e = nlohmann::json::parse(line);
    if (e["type"] != "sample") continue;
    if (e["sample"] == "pose_estimate") {
      ASSERT_EQ(e["values"].size(), 3U) << line;
      ++estimates;
    }
    if (e["sample"] == "pose_uncertainty") {
      ASSERT_EQ(e["values"].size(), 2U) << line;
      worst_sigma = std::max(worst_sigma, e["values"][0].get<double>());
    }
  }
  EXPECT_GT(estimates, 10U) << trace_out;
  EXPECT_GT(worst_sigma, 0.5);
  EXPECT_LT(worst_sigma, 40.0);
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto state = world.snapshot();
  EXPECT_EQ(state.delivered, 3U);
  ASSERT_EQ(state.mobile_estimate.valid, 1U);
  const double error_mm = std::hypot(state.mobile_estimate.state[0] - state.mobile.x_mm,
                                     state.mobile_estimate.state[1] - state.mobile.y_mm);
  std::printf("estimate at the end: %.1f mm from the truth\n", error_mm);
  EXPECT_GT(error_mm, 0.0) << "the robot's estimate is not the world's truth";
  EXPECT_LT(error_mm, 40.0);
  sim::remove_world(cell);
}

TEST(CarryingSim, LandmarksThatAreNotPointsAreRefusedWithTheParameterNamed) {
  const std::string cell = unique_cell("carrymarks");
  const auto r = run_carrying(cell, "--set 'world.landmarks=100,200;300'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("world.landmarks: landmarks must be X,Y;X,Y;... (mm) or none"),
            std::string::npos)
      << r.out << r.err;
  sim::remove_world(cell);
}

TEST(CarryingSim, WhenVisionSeesNoPartAtTheStartBothRobotsGoHome) {
  const std::string cell = unique_cell("carrynone");
  const auto r = run_carrying(cell, "--set world.parts=0");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // One IDENTIFY, the arm's HOME, the mobile robot's way home: no grasp, no movement to the station.
  EXPECT_NE(r.out.find("commands: arm 1, mobile 1, vision 1, alarms: 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: arm_idle mobile_idle avoidance_idle to_station/subgoal_free "
                       "to_station/location_free to_station/map_idle"),
            std::string::npos)
      << r.out << r.err;
  sim::remove_world(cell);
}

TEST(CarryingSim, APartThatSlipsFromTheHandIsLostAndTheOthersAreDelivered) {
  // Part 2 slips while the arm carries it to the tray: the LOAD fails, the net's slipped_in_loading sends
  // the arm back to Identification, and the task ends at rest with the alarm recorded.
  const std::string cell = unique_cell("carryslip");
  const auto r = run_carrying(cell, "--set world.slip_part=2");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM failed:loading"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alarms: 1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: arm_idle mobile_idle avoidance_idle to_station/subgoal_free "
                       "to_station/location_free to_station/map_idle"),
            std::string::npos)
      << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto state = world.snapshot();
  EXPECT_EQ(state.delivered, 2U);
  EXPECT_EQ(state.parts[1].state, sim::PartState::DROPPED);
  EXPECT_EQ(state.parts[0].state, sim::PartState::DELIVERED);
  EXPECT_EQ(state.parts[2].state, sim::PartState::DELIVERED);
  sim::remove_world(cell);
}

/// The middle of the last leg of the planned path from home to the station on the built-in floor.
mobile::Point middle_of_last_leg_to_the_station() {
  const auto& floor = mobile::OccupancyMap::default_floor();
  const auto route = mobile::PathPlanner(floor, mobile::PlannerClearance{}).plan({0, 0}, {2400, 800});
  EXPECT_GE(route.size(), 2U);
  if (route.size() < 2) return {};
  const mobile::Point a = route[route.size() - 2];
  const mobile::Point b = route.back();
  return {(a.x + b.x) / 2, (a.y + b.y) / 2};
}

/// Writes `dir`/blocked.yaml: the carrying cell with an obstacle the map does not show, 300 mm square around
/// `mid`, on the floor every endpoint of the robot sees.
void write_blocked_cell(const std::filesystem::path& dir, mobile::Point mid) {
  const std::string block = std::to_string(mid.x - 150) + "," + std::to_string(mid.y - 150) + "," +
                            std::to_string(mid.x + 150) + "," + std::to_string(mid.y + 150);
  std::string config = read_all(source_path("configs/carrying-sim.yaml"));
  for (const char* role : {"role: trajectory", "role: tracking"}) {
    ASSERT_NE(config.find(role), std::string::npos);
    for (auto at = config.find(role); at != std::string::npos; at = config.find(role, at + 1)) {
      config.insert(at + std::strlen(role), ", fault.block_path: \"" + block + "\"");
    }
  }
  config.replace(config.find("../nets/"), 8, source_path("nets/"));
  write_file(dir, "blocked.yaml", config);
}

TEST(CarryingSim, BlockedPathFailsTrackingAndTheModifiedSubgoalsStillReachTheStation) {
  // An obstacle the map does not show, across the middle of the last leg to the station.
  const auto dir = scratch_dir();
  write_blocked_cell(dir, middle_of_last_leg_to_the_station());
  const std::string cell = unique_cell("carryblock");
  const auto r =
      run_cellnet("run blocked.yaml --until-idle --set cell=" + cell + " --set world.parts=1" + SLOW_BUILD_SETS, dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM failed:to_station/track_subgoal"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("subgoals modified after a blockage"), std::string::npos) << r.err;
  EXPECT_EQ(count_of(r.err, "part unloaded at the depository"), 1U) << r.err;
  // The blockage handled, no token is lost: the net is back at rest.
  EXPECT_NE(r.out.find("final marking: arm_idle mobile_idle avoidance_idle to_station/subgoal_free "
                       "to_station/location_free to_station/map_idle"),
            std::string::npos)
      << r.out;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  EXPECT_EQ(world.snapshot().delivered, 1U);
  sim::remove_world(cell);
}

// The map the trajectory controllers plan on goes into the trace for the live page's floor: its bounds, the
// built-in floor's four obstacles, and the cells the robot's sensors marked where the unmapped obstacle stands,
// as row runs of five and more values (so the trace keeps a sample's values past its third).
TEST(CarryingSim, TheTraceCarriesTheMapItsObstaclesAndTheCellsTheRobotSaw) {
  const auto dir = scratch_dir();
  const mobile::Point block = middle_of_last_leg_to_the_station();
  write_blocked_cell(dir, block);
  const std::string cell = unique_cell("carrymap");
  std::vector<std::string> args{"run", "blocked.yaml", "--until-idle", "--set", "cell=" + cell, "--set", "world.parts=1"};
  if (!SLOW_BUILD_SETS.empty()) args.insert(args.end(), {"--set", "world.time_scale=4"});
  const auto [run_out, trace_out] = run_traced(args, dir, cell);
  if (HasFailure()) return;
  const auto& floor = mobile::OccupancyMap::default_floor();
  std::map<std::string, std::size_t> maps;
  std::set<std::pair<std::string, std::vector<double>>> obstacles;
  std::size_t seen_near_block = 0;
  std::istringstream lines(trace_out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const auto e = nlohmann::json::parse(line);
    if (e["type"] != "sample") continue;
    const auto values = e["values"].get<std::vector<double>>();
    ASSERT_EQ(values.size(), e["count"].get<std::size_t>()) << "every value kept: " << line;
    const std::string device = e["device"];
    if (e["sample"] == "robot") {
      EXPECT_EQ(values, std::vector<double>{0}) << line;
    }
    if (e["sample"] == "map") {
      const auto& b = floor.bounds();
      EXPECT_EQ(values, (std::vector<double>{b.x0, b.y0, b.x1, b.y1, floor.cell_mm(), 4})) << line;
      ++maps[device];
    }
    if (e["sample"] == "obstacle") obstacles.insert({device, values});
    if (e["sample"] == "map_row") {
      ASSERT_EQ(values.size() % 2, 1U) << line;
      const double y = floor.bounds().y0 + (values[0] + 0.5) * floor.cell_mm();
      for (std::size_t i = 1; i + 1 < values.size(); i += 2) {
        for (double c = values[i]; c < values[i] + values[i + 1]; ++c) {
          const double x = floor.bounds().x0 + (c + 0.5) * floor.cell_mm();
          if (std::hypot(x - block.x, y - block.y) < 400) ++seen_near_block;
        }
      }
    }
  }
  // The trajectory controllers (mobile, mobile_trajectory) send the map; the tracking one plans on none.
  EXPECT_GE(maps["mobile_trajectory"], 1U) << trace_out;
  EXPECT_EQ(maps.count("mobile_tracking"), 0U);
  const auto& rects = floor.obstacles();
  ASSERT_EQ(rects.size(), 4U);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const std::vector<double> rect{rects[i].x0, rects[i].y0, rects[i].x1, rects[i].y1, static_cast<double>(i)};
    EXPECT_TRUE(obstacles.contains({"mobile_trajectory", rect})) << "obstacle " << i << "\n" << trace_out;
  }
  EXPECT_GT(seen_near_block, 0U) << "no seen map cell near the unmapped obstacle\n" << trace_out;
  sim::remove_world(cell);
}

TEST(CarryingSim, EveryDeviceInItsOwnProcessDeliversEveryPart) {
  const std::string cell = unique_cell("carryproc");
  const auto r = run_cellnet("run " + source_path("configs/carrying-sim-process.yaml") +
                                 " --until-idle --set cell=" + cell + SLOW_BUILD_SETS,
                             scratch_dir());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("lost devices: 0"), std::string::npos) << r.out;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  EXPECT_EQ(world.snapshot().delivered, 3U);
  sim::remove_world(cell);
}

TEST(CarryingSim, RadioDropOutFailsTheTrackingAndTheUnhandledAlarmStopsTheCell) {
  // The tracking controller's radio goes silent 3 s (cell clock) after the start, for 60 s: its TRACK fails
  // (link time-out), the net treats it as a blockage, and turning in place fails too: this net has no
  // handler for that, so `--until-idle` ends with exit 3 and the alarm named.
  const std::string cell = unique_cell("carrydrop");
  const auto r = run_with_radio_dropout("role: tracking", "3,60", cell, "");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM failed:to_station/track_subgoal"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unhandled alarm: failed:to_station/find_way_past"), std::string::npos) << r.out;
  sim::remove_world(cell);
}

TEST(CarryingSim, RadioDropOutOnTheWayToTheDepositoryHaltsTheMobileRobotAsTheNetPrescribes) {
  // One part; its movement to the depository runs from about 22 s to 37 s of the cell clock. The radio of
  // `mobile` (the first `role: trajectory`: the robot's own endpoint, which runs MOVE_TO) goes silent from 26
  // s after its start: MOVE_TO times out, and the net's link_lost_to_depository halts the robot (paper Fig.
  // 19) until the operator resumes it.
  const std::string cell = unique_cell("carrydepot");
  const auto r = run_with_radio_dropout("role: trajectory", "26,30", cell, "--set world.parts=1");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM failed:to_depository"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alarms: 1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: arm_idle end_of_task mobile_halted avoidance_idle"), std::string::npos)
      << r.out;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  EXPECT_EQ(world.snapshot().parts[0].state, sim::PartState::ON_MOBILE)
      << "the part stays on the halted robot";
  sim::remove_world(cell);
}

TEST(CarryingSim, ARadioDropOutTheNetHandlesKeepsTheArmsGraspRunningToItsEnd) {
  // Two parts. While the mobile robot carries the first to the depository the arm grasps the second; the
  // robot's radio goes silent in the middle of that grasp (26 s after the device starts, on a cell clock 4 times
  // real time; a slow grip makes the grasp last about 11 s). MOVE_TO fails, and the net has a branch for it
  // (link_lost_to_depository): the supervisor stops no device (paper Fig. 19), so the grasp runs to its end
  // and the part is in the hand.
  std::string config = read_all(source_path("configs/carrying-sim.yaml"));
  const std::string arm = "{name: arm, plugin: arm}";
  const std::string role = "role: trajectory";
  ASSERT_NE(config.find(arm), std::string::npos);
  ASSERT_NE(config.find(role), std::string::npos);
  config.replace(config.find(arm), arm.size(), "{name: arm, plugin: arm, params: {hand.force_rate: 0.25}}");
  config.insert(config.find(role) + role.size(), ", fault.radio_dropout: \"26,30\"");
  config.replace(config.find("../nets/"), 8, source_path("nets/"));
  const auto dir = scratch_dir();
  write_file(dir, "dropout.yaml", config);
  const std::string cell = unique_cell("carrygrasp");
  const auto r = run_cellnet("run dropout.yaml --until-idle --log-commands --set cell=" + cell +
                                 " --set world.parts=2 --set world.time_scale=4",
                             dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto alarm = r.out.find(
      "ALARM failed:to_depository (place to_depository, reason: radio link lost: no report from the robot for ");
  ASSERT_NE(alarm, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the net processes it (transition link_lost_to_depository)", alarm), std::string::npos)
      << r.out;
  // The second GRASP went out before the alarm, and it ended well: no failed:grasp, nothing stopped.
  const auto first_grasp = r.out.find("to arm: GRASP (place grasp)");
  ASSERT_NE(first_grasp, std::string::npos) << r.out;
  const auto second_grasp = r.out.find("to arm: GRASP (place grasp)", first_grasp + 1);
  ASSERT_NE(second_grasp, std::string::npos) << r.out;
  EXPECT_LT(second_grasp, alarm) << "the drop-out came before the second grasp began: " << r.out;
  EXPECT_EQ(r.out.find("ALARM failed:grasp"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("STOP CELL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alarms: 1,"), std::string::npos) << r.out;
  // The arm holds the second part at the station, waiting for the halted robot.
  EXPECT_NE(r.out.find("final marking: grasp part_found mobile_halted"), std::string::npos) << r.out;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto state = world.snapshot();
  EXPECT_EQ(state.parts[0].state, sim::PartState::ON_MOBILE);
  EXPECT_EQ(state.parts[1].state, sim::PartState::IN_HAND) << "the grasp ran to its end";
  sim::remove_world(cell);
}

}  // namespace
}  // namespace cellnet::test
