// SPDX-License-Identifier: Apache-2.0
// The arm plugin loaded as a real .so by `cellnet run`, running the nets' own programs against the
// simulated world: it grasps a part at the station and loads it onto the mobile robot's tray.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "cellnet/arm/articulated_servo.hpp"
#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

std::string cell_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return "t" + std::to_string(getpid()) + "-" + std::string(info->name()).substr(0, 30);
}

// Grasp, load, go home; a failed LOAD (the part slipped) goes to part_lost.
std::string net_text() {
  return "net: arm_cell\nplaces:\n"
         "  - {id: ready, tokens: 1}\n"
         "  - {id: grasp, action: " + station_arm_action("GRASP", "grasp_part.prg") + "}\n"
         "  - {id: load, action: " + station_arm_action("LOAD", "load_part.prg") + "}\n"
         "  - {id: home, action: " + station_arm_action("HOME", "arm_home.prg") + "}\n"
         "  - {id: part_lost}\n  - {id: finished}\n"
         "transitions:\n"
         "  - {id: go, in: [ready], out: [grasp], permissive: [start]}\n"
         "  - {id: grasped, in: [grasp], out: [load]}\n"
         "  - {id: loaded, in: [load], out: [home]}\n"
         "  - {id: lost, in: [load], out: [part_lost], permissive: [\"failed:load\"]}\n"
         "  - {id: homed, in: [home], out: [finished]}\n";
}

// With the mobile robot standing at its floor origin, the floor frame puts its tray where station.pos
// taught `mobile_tray`.
std::string write_cell(const std::filesystem::path& dir, const std::string& cell, const std::string& extra_params) {
  write_file(dir, "net.yaml", net_text());
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_PLUGIN_DIR) +
                 "]\ndevices:\n  - {name: arm, plugin: arm, params: {part_pose: world, sim.floor: \"150 330 0 0 0 0\"" +
                 extra_params + "}}\nautostart: true\nworld: {time_scale: 5, parts: 2}\n");
  return cell;
}

// Grasp, load, home with the arm `extra_params` make: the first part is on the tray, the arm home and empty.
void expect_first_part_loaded(const std::string& extra_params) {
  const auto dir = scratch_dir();
  const auto cell = write_cell(dir, cell_name(), extra_params);
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto s = world.snapshot();
  EXPECT_EQ(s.parts[0].state, sim::PartState::ON_MOBILE);
  EXPECT_EQ(s.parts[1].state, sim::PartState::AT_STATION);
  EXPECT_EQ(s.hand.held_part, 0u);
  EXPECT_NEAR(s.hand.tool_z_mm, 300, 1.0);  // home again
  sim::remove_world(cell);
}

TEST(ArmCell, ArmGraspsAPartFromTheWorldAndLoadsItOntoTheTray) { expect_first_part_loaded(""); }

TEST(ArmCell, PartSlippingDuringTransportIsDroppedAndTheNetHandlesTheFailure) {
  const auto dir = scratch_dir();
  const auto cell = write_cell(dir, cell_name(), ", fault.slip_part: \"1\"");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: part_lost"), std::string::npos) << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto s = world.snapshot();
  EXPECT_EQ(s.parts[0].state, sim::PartState::DROPPED);
  EXPECT_EQ(s.dropped, 1u);
  sim::remove_world(cell);
}

// One GRASP place running `program` (written as prog.prg) with `positions`; a failure goes to recovered.
void write_one_command_cell(const std::filesystem::path& dir, const std::string& cell, const std::string& program,
                            const std::string& positions, const std::string& arm_params) {
  write_file(dir, "prog.prg", program);
  write_file(dir, "net.yaml",
             "net: one\nplaces:\n  - {id: ready, tokens: 1}\n"
             "  - {id: grasp, action: {device: arm, command: GRASP, program: prog.prg, positions: " +
                 positions + "}}\n  - {id: recovered}\n  - {id: finished}\n"
                 "transitions:\n  - {id: go, in: [ready], out: [grasp], permissive: [start]}\n"
                 "  - {id: ok, in: [grasp], out: [finished]}\n"
                 "  - {id: recover, in: [grasp], out: [recovered], permissive: [\"failed:grasp\"]}\n");
  write_file(dir, "cell.yaml", "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_PLUGIN_DIR) +
                                   "]\ndevices:\n  - {name: arm, plugin: arm, params: {part_pose: world" + arm_params +
                                   "}}\nautostart: true\nworld: {time_scale: 5}\n");
}

TEST(ArmCell, BadProgramFailsTheCommandWithItsFileAndLine) {
  const auto dir = scratch_dir();
  const auto cell = cell_name();
  write_one_command_cell(dir, cell, "APPRO part 50\nGRAP\n", source_path("nets/programs/station.pos"), "");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: recovered"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("prog.prg:2:1: unknown statement 'GRAP' (did you mean 'GRASP'?)"), std::string::npos)
      << r.out << r.err;
  sim::remove_world(cell);
}

TEST(ArmCell, ArticulatedArmGraspsAPartAndLoadsItOntoTheTray) { expect_first_part_loaded(", model: puma560"); }

TEST(ArmCell, ArticulatedArmRefusesATargetOutOfReachWithTheProgramsFileAndLine) {
  const auto dir = scratch_dir();
  const auto cell = cell_name();
  write_file(dir, "far.pos", "far 250.0 0.0 1400.0 0.0 0.0 0.0\n");
  write_one_command_cell(dir, cell, "SPEED 50\nMOVES far\n", (dir / "far.pos").string(), ", model: kr6_r900, axis.z: \"-50 2000 300 1500\"");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: recovered"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("prog.prg:2: MOVES: "), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("unreachable: the wrist centre is out of the arm's reach"), std::string::npos)
      << r.out << r.err;
  sim::remove_world(cell);
}

// `name joints j1 ... j6` for the PUMA 560 standing at its default base with the tool at `tool`, on the
// configuration the simulated arm starts in (from home) or, with `other`, on another one.
std::string precision_point(const std::string& name, const arm::AxisVector& tool, bool other = false) {
  const auto model = *arm::arm_model("puma560");
  std::string error;
  auto servo = arm::ArticulatedServo::make(model, model.base, {250, 0, 300, 0}, {}, error);
  EXPECT_TRUE(servo) << error;
  auto q = servo->joints_at(tool, error);
  EXPECT_TRUE(q) << error;
  if (other) {
    for (const auto& solution : servo->kinematics().inverse(model.base.inverse() * arm::tool_pose(tool), *q).solutions) {
      if (!servo->check_joints(solution).empty()) q = solution;
    }
  }
  char line[256];
  std::snprintf(line, sizeof line, "%s joints %.6f %.6f %.6f %.6f %.6f %.6f\n", name.c_str(), (*q)[0], (*q)[1],
                (*q)[2], (*q)[3], (*q)[4], (*q)[5]);
  return line;
}

TEST(ArmCell, ArticulatedArmTurnsToAPrecisionPointGivenInJointAnglesAndMovesStraightFromIt) {
  const auto dir = scratch_dir();
  const auto cell = cell_name();
  write_file(dir, "joints.pos", precision_point("lift", {420, 120, 180, 35}) + "over 380.0 -90.0 220.0 0 0 -20\n");
  write_one_command_cell(dir, cell, "MOVE lift\nMOVES over\nMOVE lift\n", (dir / "joints.pos").string(),
                         ", model: puma560, sim.table: \"0 0 0 0 0 0\"");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto s = world.snapshot();
  // The table frame is the arm's base frame here: the tool is where the joints put it.
  EXPECT_NEAR(s.hand.tool_x_mm, 420, 0.5);
  EXPECT_NEAR(s.hand.tool_y_mm, 120, 0.5);
  EXPECT_NEAR(s.hand.tool_z_mm, 180, 0.5);
  EXPECT_NEAR(s.hand.tool_yaw_deg, 35, 0.5);
  sim::remove_world(cell);
}

TEST(ArmCell, APrecisionPointTheArmCannotTurnToFailsWithTheProgramsLine) {
  const auto dir = scratch_dir();
  const auto flipped = cell_name();
  write_file(dir, "joints.pos", precision_point("flip", {420, 120, 180, 35}, true));
  write_one_command_cell(dir, flipped, "SPEED 50\nMOVE flip\n", (dir / "joints.pos").string(), ", model: puma560");
  auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: recovered"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("prog.prg:2: MOVE: precision point 'flip': "), std::string::npos) << r.out << r.err;
  sim::remove_world(flipped);
  // The Cartesian arm has no joints to take them.
  const auto cartesian = cell_name() + "c";
  write_one_command_cell(dir, cartesian, "MOVE flip\n", (dir / "joints.pos").string(), "");
  r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_NE(r.out.find("final marking: recovered"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("prog.prg:1: MOVE: position 'flip' is given in joint angles, and this arm has no "
                                 "joints"),
            std::string::npos)
      << r.out << r.err;
  sim::remove_world(cartesian);
}

}  // namespace
}  // namespace cellnet::test

namespace cellnet::test {
namespace {

TEST(ArmCell, ShippedArmConfigLoadsEveryPartAndEndsAtHome) {
  const auto cell = cell_name();
  const auto r = run_cellnet("run " + source_path("configs/arm-sim.yaml") + " --until-idle --set cell=" + cell +
                                 " --set world.slip_part=2",
                             scratch_dir());
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto s = world.snapshot();
  ASSERT_EQ(s.part_count, 3u);
  EXPECT_EQ(s.parts[0].state, sim::PartState::ON_MOBILE);
  EXPECT_EQ(s.parts[1].state, sim::PartState::DROPPED);
  EXPECT_EQ(s.parts[2].state, sim::PartState::ON_MOBILE);
  sim::remove_world(cell);
}

}  // namespace
}  // namespace cellnet::test

namespace cellnet::test {
namespace {

// Fig. 4b's way: the net commands the arm's motions and the hand's grasp as places of their own.
TEST(HandCell, HandDeviceGraspsWhereTheArmDevicePutTheFingers) {
  const auto dir = scratch_dir();
  const auto cell = cell_name();
  const std::string positions = source_path("nets/programs/station.pos");
  write_file(dir, "net.yaml",
             "net: hand_cell\nplaces:\n  - {id: ready, tokens: 1}\n"
             "  - {id: to_part, action: {device: arm, command: MOVE, positions: " + positions +
                 ", params: {target: part}}}\n"
                 "  - {id: grip, action: {device: hand, command: GRASP, params: {force: \"20\"}}}\n"
                 "  - {id: lift, action: {device: arm, command: DEPARTS, params: {distance: \"80\"}}}\n"
                 "  - {id: finished}\n"
                 "transitions:\n  - {id: go, in: [ready], out: [to_part], permissive: [start]}\n"
                 "  - {id: at_part, in: [to_part], out: [grip]}\n  - {id: gripped, in: [grip], out: [lift]}\n"
                 "  - {id: lifted, in: [lift], out: [finished]}\n");
  write_file(dir, "cell.yaml", "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_PLUGIN_DIR) +
                                   "]\ndevices:\n  - {name: arm, plugin: arm, params: {part_pose: world}}\n"
                                   "  - {name: hand, plugin: hand}\nautostart: true\nworld: {time_scale: 5}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out << r.err;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  ASSERT_TRUE(world.attached()) << error;
  const auto s = world.snapshot();
  EXPECT_EQ(s.parts[0].state, sim::PartState::IN_HAND);
  EXPECT_EQ(s.hand.held_part, 1u);
  EXPECT_NEAR(s.hand.tool_z_mm, 80, 1.0);
  EXPECT_GT(s.hand.force_n, 0);
  sim::remove_world(cell);
}

TEST(HandCell, ARealGripperBackendIsRefusedNamingTheSeamToImplement) {
  const auto dir = scratch_dir();
  const auto cell = cell_name();
  write_file(dir, "net.yaml",
             "net: hand_only\nplaces:\n  - {id: ready, tokens: 1}\n"
             "  - {id: grip, action: {device: hand, command: GRASP}}\n  - finished\n"
             "transitions:\n  - {id: go, in: [ready], out: [grip], permissive: [start]}\n"
             "  - {id: gripped, in: [grip], out: [finished]}\n");
  write_file(dir, "cell.yaml", "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_PLUGIN_DIR) +
                                   "]\ndevices:\n  - {name: hand, plugin: hand, backend: real}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("implement cellnet::hand::GripperBackend"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
