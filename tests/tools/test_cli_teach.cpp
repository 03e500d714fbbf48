// SPDX-License-Identifier: Apache-2.0
// Teach-in of positions (paper section 4.2) against a running simulated cell: `cellnet teach --script` jogs
// the arm through its normal command path, records three positions into the position file (its comments and
// other positions kept), and a program of the net that uses them takes the arm to each.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "background_cellnet.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

#ifdef CELLNET_SANITIZED
// The sanitizers slow the arm's simulation several times: at five times real time an articulated arm's
// device on a loaded machine would spend its steps catching up with the cell clock.
constexpr const char* TEACH_TIME_SCALE = "2";
#else
constexpr const char* TEACH_TIME_SCALE = "5";
#endif

std::string teach_cell_name(const std::string& what) { return "t" + std::to_string(getpid()) + "-teach" + what; }

/// A cell with one arm, idle until the operator signal `visit`: then one place runs visit.prg, which moves
/// to the three taught positions of taught.pos.
void write_teach_cell(const std::filesystem::path& dir, const std::string& cell, bool allow_teach,
                      const std::string& arm_params = "") {
  write_file(dir, "visit.prg", "SPEED 50\nMOVE p1\nMOVES p2\nMOVES p3\n");
  write_file(dir, "net.yaml",
             "net: teach\nplaces:\n  - {id: ready, tokens: 1}\n"
             "  - {id: visiting, action: {device: arm, command: VISIT, program: visit.prg, positions: taught.pos}}\n"
             "  - {id: finished}\n  - {id: refused}\n"
             "transitions:\n  - {id: go, in: [ready], out: [visiting], permissive: [visit]}\n"
             "  - {id: visited, in: [visiting], out: [finished]}\n"
             "  - {id: failed, in: [visiting], out: [refused], permissive: [\"failed:visiting\"]}\n");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: arm, plugin: arm, params: {part_pose: world" + arm_params +
                 "}}\nautostart: true\n"
                 "world: {time_scale: " + TEACH_TIME_SCALE + "}\n" + (allow_teach ? "allow_teach: true\n" : ""));
  write_file(dir, "taught.pos",
             "# Positions of the teach test (taught with cellnet teach)\n"
             "table 250.0 -200.0 0.0 0.0 0.0 0.0\n"
             "p2 1.0 2.0 3.0 0.0 0.0 0.0   # an old p2, taught again in place\n");
}

bool cell_answers(const std::string& cell, const std::filesystem::path& dir) {
  return eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }, std::chrono::seconds(60));
}

/// Stops the cell in order; its run ends well.
void expect_stops(BackgroundCellnet& run, const std::string& cell, const std::filesystem::path& dir) {
  ASSERT_EQ(run_cellnet("stop " + cell, dir).exit_code, 0);
  EXPECT_EQ(run.wait(std::chrono::seconds(60)), 0) << run.err();
}

/// Raises `visit`, so that the net's program visits the taught positions; true once it ended (bounded).
bool visits(const std::string& cell, const std::filesystem::path& dir) {
  if (run_cellnet("signal " + cell + " visit=1", dir).exit_code != 0) return false;
  return eventually(
      [&] {
        const auto status = run_cellnet("status " + cell + " --json", dir);
        return status.exit_code == 0 && json::parse(status.out)["firings"].get<int>() >= 2;
      },
      std::chrono::seconds(120));
}

/// The numbers of taught position `name` of `file` (x y z roll pitch yaw in the base frame).
std::vector<double> taught(const std::filesystem::path& file, const std::string& name) {
  const auto loaded = robot::load_positions(file.string());
  std::string error;
  const auto pose = loaded.table.resolve(name, error);
  return pose ? robot::pose_numbers(*pose) : std::vector<double>{};
}

/// The --json lines of a `cellnet teach` run.
std::vector<json> teach_lines(const std::string& out) {
  std::vector<json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  return lines;
}

TEST(CliTeach, ScriptTeachesThreePositionsAndTheNetsProgramTakesTheArmToEach) {
  const auto dir = scratch_dir();
  const std::string cell = teach_cell_name("three");
  write_teach_cell(dir, cell, true);
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_answers(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  ASSERT_TRUE(eventually([&] { return tracer.err().find("trace: following") != std::string::npos; }))
      << tracer.err();

  write_file(dir, "teach.txt",
             "where\nstep 20\nx+\nx+   # 40 mm forward\nr p1\nz-\ny-\nr p2\nstep 5\nyaw+\nx-\nr p3\n"
             "open\nclose\nopen\nq\nx+  # after q: not run\n");
  // No --positions: the position file the net's action place of the arm names (taught.pos) is the one written.
  const auto r = run_cellnet("teach " + cell + " arm --script teach.txt --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto lines = teach_lines(r.out);
  ASSERT_EQ(lines.size(), 15U) << r.out;
  for (const auto& l : lines) EXPECT_TRUE(l["ok"].get<bool>()) << l.dump();
  const auto home = lines[0]["pose"].get<std::vector<double>>();
  ASSERT_EQ(home.size(), 4U);

  // Where the jogs took the tool: the recorded positions, each within a millimetre of it.
  const std::vector<std::vector<double>> expected = {{home[0] + 40, home[1], home[2], home[3]},
                                                     {home[0] + 40, home[1] - 20, home[2] - 20, home[3]},
                                                     {home[0] + 35, home[1] - 20, home[2] - 20, home[3] + 5}};
  const char* names[] = {"p1", "p2", "p3"};
  for (int i = 0; i < 3; ++i) {
    const auto p = taught(dir / "taught.pos", names[i]);
    ASSERT_EQ(p.size(), 6U) << names[i];
    EXPECT_NEAR(p[0], expected[i][0], 1.0) << names[i];
    EXPECT_NEAR(p[1], expected[i][1], 1.0) << names[i];
    EXPECT_NEAR(p[2], expected[i][2], 1.0) << names[i];
    // A degree: under the sanitizers the wrist may still be settling by a few tenths when the pose is read.
    EXPECT_NEAR(p[5], expected[i][3], 1.0) << names[i];
  }
  // The file keeps its comment, its other position and p2's line where it stood.
  const std::string file = read_all(dir / "taught.pos");
  EXPECT_EQ(file.find("# Positions of the teach test (taught with cellnet teach)\ntable 250.0 -200.0 0.0 0.0 0.0 0.0\np2 "),
            0U)
      << file;
  EXPECT_NE(file.find("# an old p2, taught again in place"), std::string::npos) << file;
  EXPECT_LT(file.find("p2 "), file.find("p1 ")) << file;

  // The net's program uses them: the arm passes through each.
  ASSERT_TRUE(visits(cell, dir));
  ASSERT_NO_FATAL_FAILURE(expect_stops(run, cell, dir));
  ASSERT_EQ(tracer.wait(std::chrono::seconds(60)), 0) << tracer.err();
  EXPECT_NE(run.out().find("final marking: finished"), std::string::npos) << run.out();
  EXPECT_NE((run.out() + run.err()).find("teach: arm MOVES"), std::string::npos) << run.err();
  double closest[3] = {1e9, 1e9, 1e9};
  bool seen_visit = false;
  std::istringstream events(tracer.out());
  for (std::string line; std::getline(events, line);) {
    const auto e = json::parse(line);
    if (e["type"] == "fire" && e.value("transition", "") == "go") seen_visit = true;
    if (!seen_visit || e["type"] != "sample" || e["sample"] != "pose") continue;
    const auto v = e["values"].get<std::vector<double>>();
    for (int i = 0; i < 3; ++i) {
      const auto p = taught(dir / "taught.pos", names[i]);
      closest[i] = std::min(closest[i], std::hypot(v[0] - p[0], v[1] - p[1], v[2] - p[2]));
    }
  }
  EXPECT_TRUE(seen_visit) << tracer.out().substr(0, 2000);
  for (int i = 0; i < 3; ++i) EXPECT_LT(closest[i], 1.0) << names[i];
  sim::remove_world(cell);
}

TEST(CliTeach, NothingMovesUnlessTheCellAllowsTeachAndAJogBeyondTheLimitsFails) {
  const auto dir = scratch_dir();
  const std::string cell = teach_cell_name("refuse");
  write_teach_cell(dir, cell, false);
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_answers(cell, dir)) << run.err();
  write_file(dir, "jog.txt", "x+\n");
  const auto refused = run_cellnet("teach " + cell + " arm --positions taught.pos --script jog.txt", dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE((refused.out + refused.err).find("does not allow teach-in (cell.yaml needs `allow_teach: true`)"),
            std::string::npos)
      << refused.out << refused.err;
  EXPECT_EQ(refused.out.find("x+"), std::string::npos) << "the session ends before any jog: " << refused.out;
  ASSERT_NO_FATAL_FAILURE(expect_stops(run, cell, dir));
  sim::remove_world(cell);

  write_teach_cell(dir, cell, true);
  BackgroundCellnet again({"run", "cell.yaml"}, dir, "cell2");
  ASSERT_TRUE(cell_answers(cell, dir)) << again.err();
  write_file(dir, "far.txt", "step 1000\nz+\nwhere\n");
  const auto far = run_cellnet("teach " + cell + " arm --positions taught.pos --script far.txt", dir);
  EXPECT_EQ(far.exit_code, 3) << far.out << far.err;
  EXPECT_NE(far.out.find("z+: FAILED: "), std::string::npos) << far.out;
  write_file(dir, "joint.txt", "j1+\n");
  const auto no_joints = run_cellnet("teach " + cell + " arm --positions taught.pos --script joint.txt", dir);
  EXPECT_EQ(no_joints.exit_code, 3) << no_joints.out << no_joints.err;
  EXPECT_NE(no_joints.out.find("j1+: FAILED: device 'arm' reports no joint angles"), std::string::npos)
      << no_joints.out;
  const auto bad = run_cellnet("teach " + cell + " arm --positions taught.pos --script jog.txt --frame nowhere", dir);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("taught.pos: no frame 'nowhere' to jog in"), std::string::npos) << bad.err;
  write_file(dir, "typo.txt", "x+\nrecrod p1\n");
  const auto typo = run_cellnet("teach " + cell + " arm --positions taught.pos --script typo.txt", dir);
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_NE(typo.err.find("typo.txt:2:1: error: unknown teach action 'recrod'"), std::string::npos) << typo.err;
  // The e-stop holds every jog.
  ASSERT_EQ(run_cellnet("signal " + cell + " estop=1", dir).exit_code, 0);
  const auto held = run_cellnet("teach " + cell + " arm --positions taught.pos --script jog.txt", dir);
  EXPECT_EQ(held.exit_code, 1);
  EXPECT_NE(held.err.find("the emergency stop of cell '" + cell + "' is on: nothing moves"), std::string::npos)
      << held.err;
  ASSERT_NO_FATAL_FAILURE(expect_stops(again, cell, dir));
  sim::remove_world(cell);
}

/// "" once the arm takes a command outside the net (opening the gripper), else what teach said last: the arm
/// may attach and send its first pose and joints after the cell answers (slowly, under the sanitizers).
std::string arm_takes_commands(const std::string& cell, const std::filesystem::path& dir) {
  write_file(dir, "open.txt", "open\n");
  std::string last = "no answer";
  const bool taken = eventually(
      [&] {
        const auto r = run_cellnet("teach " + cell + " arm --script open.txt", dir);
        last = r.out + r.err;
        return r.exit_code == 0;
      },
      std::chrono::seconds(120));
  return taken ? "" : last;
}

/// The joint angles a --json line of `cellnet teach` reports.
std::vector<double> joints_of(const json& line) { return line.at("joints").get<std::vector<double>>(); }

TEST(CliTeach, JointJogsTurnOneJointOfTheArticulatedArmAtATimeWithinItsTravel) {
  const auto dir = scratch_dir();
  const std::string cell = teach_cell_name("joints");
  write_teach_cell(dir, cell, true, ", model: puma560");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_answers(cell, dir)) << run.err();
  ASSERT_EQ(arm_takes_commands(cell, dir), "") << run.err();
  write_file(dir, "joints.txt", "where\nstep 10\nj1+\nj1+\nj3-\nr q1\nstep 400\nj2+\nwhere\nstep 5\nj5+\nq\n");
  const auto r = run_cellnet("teach " + cell + " arm --script joints.txt --json", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;  // the jog beyond joint 2's travel failed; the rest went on
  const auto lines = teach_lines(r.out);
  ASSERT_EQ(lines.size(), 11U) << r.out;
  const auto start = joints_of(lines[0]);
  ASSERT_EQ(start.size(), 6U);
  // Each jog turned its joint by the step and left the other arm joints where they were (within the drives'
  // settling); the wrist turned along so that the tool still points down.
  const std::vector<std::pair<int, std::vector<double>>> after = {{2, {10, 0, 0}}, {3, {20, 0, 0}}, {4, {20, 0, -10}}};
  for (const auto& [at, turned] : after) {
    ASSERT_TRUE(lines[at]["ok"].get<bool>()) << lines[at].dump();
    const auto q = joints_of(lines[at]);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(q[i], start[i] + turned[i], 0.1) << lines[at].dump();
  }
  // Joint 1 turns the tool about the vertical with it; joint 3 moves it in its vertical plane, yaw unchanged.
  const auto before_j3 = lines[3]["pose"].get<std::vector<double>>();
  const auto after_j3 = lines[4]["pose"].get<std::vector<double>>();
  EXPECT_NEAR(after_j3[3], before_j3[3], 0.5);
  EXPECT_GT(std::hypot(after_j3[0] - before_j3[0], after_j3[2] - before_j3[2]), 20.0);
  // The pose there is recorded like any other, and a jog beyond the joint's travel fails saying so, unmoved.
  EXPECT_TRUE(lines[5]["ok"].get<bool>()) << lines[5].dump();
  const auto q1 = taught(dir / "taught.pos", "q1");
  ASSERT_EQ(q1.size(), 6U);
  const auto pose = lines[4]["pose"].get<std::vector<double>>();
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(q1[i], pose[i], 1.0);
  EXPECT_FALSE(lines[7]["ok"].get<bool>());
  // (joint 2 itself, or the wrist that would have to follow it, leaves its travel)
  EXPECT_NE(lines[7]["message"].get<std::string>().find("precision point 'jog': "), std::string::npos)
      << lines[7].dump();
  EXPECT_NE(lines[7]["message"].get<std::string>().find("travel"), std::string::npos) << lines[7].dump();
  const auto still = joints_of(lines[8]);
  const auto at_q1 = joints_of(lines[4]);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(still[i], at_q1[i], 0.1);
  // Joint 5 alone would tilt the tool: refused, saying why.
  EXPECT_FALSE(lines[10]["ok"].get<bool>());
  EXPECT_NE(lines[10]["message"].get<std::string>().find("joint 5 cannot turn on its own while the wrist keeps the "
                                                         "tool pointing down"),
            std::string::npos)
      << lines[10].dump();
  ASSERT_NO_FATAL_FAILURE(expect_stops(run, cell, dir));
  sim::remove_world(cell);
}

TEST(CliTeach, JointModeRecordsAPrecisionPointThatTheNetsMoveTurnsTheArmBackTo) {
  const auto dir = scratch_dir();
  const std::string cell = teach_cell_name("precision");
  write_teach_cell(dir, cell, true, ", model: puma560");
  write_file(dir, "visit.prg", "SPEED 50\nMOVE p1\n");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_answers(cell, dir)) << run.err();
  ASSERT_EQ(arm_takes_commands(cell, dir), "") << run.err();
  // In joint mode `r` records the joint angles; back in tool mode it records the pose, as before.
  write_file(dir, "record.txt", "joints\nstep 10\nj1+\nj3-\nr p1\nwhere\ntool\nj1+\nr p2\nq\n");
  const auto r = run_cellnet("teach " + cell + " arm --script record.txt --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto lines = teach_lines(r.out);
  ASSERT_EQ(lines.size(), 9U) << r.out;
  for (const auto& l : lines) EXPECT_TRUE(l["ok"].get<bool>()) << l.dump();
  EXPECT_NE(lines[4]["message"].get<std::string>().find("taught p1 in joints"), std::string::npos) << lines[4].dump();

  const auto loaded = robot::load_positions((dir / "taught.pos").string());
  ASSERT_TRUE(loaded.ok()) << robot::format(loaded.problems);
  const robot::JointPosition* p1 = loaded.table.joints("p1");
  ASSERT_NE(p1, nullptr) << read_all(dir / "taught.pos");
  const auto at_p1 = joints_of(lines[4]);  // the joints it recorded (a later `where` sees the drives settle on)
  ASSERT_EQ(p1->angles_deg.size(), 6U);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(p1->angles_deg[i], at_p1[i], 1e-3);
  EXPECT_EQ(loaded.table.joints("p2"), nullptr) << "p2 was recorded in tool mode";
  const auto p2 = taught(dir / "taught.pos", "p2");
  const auto at_p2 = lines[8]["pose"].get<std::vector<double>>();
  ASSERT_EQ(p2.size(), 6U);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p2[i], at_p2[i], 0.01);
  const std::string file = read_all(dir / "taught.pos");
  EXPECT_EQ(file.find("# Positions of the teach test (taught with cellnet teach)\ntable 250.0 -200.0 0.0 0.0 0.0 0.0\np2 "),
            0U)
      << file;
  EXPECT_NE(file.find("# an old p2, taught again in place"), std::string::npos) << file;

  // The net's `MOVE p1` turns the arm's joints back to the recorded angles (it stands 10 degrees of joint 1 off).
  ASSERT_TRUE(visits(cell, dir));
  write_file(dir, "where.txt", "where\n");
  const auto where = run_cellnet("teach " + cell + " arm --script where.txt --json", dir);
  ASSERT_EQ(where.exit_code, 0) << where.out << where.err;
  const auto there = teach_lines(where.out);
  ASSERT_EQ(there.size(), 1U) << where.out;
  const auto q = joints_of(there[0]);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(q[i], p1->angles_deg[i], 0.1) << where.out;
  ASSERT_NO_FATAL_FAILURE(expect_stops(run, cell, dir));
  EXPECT_NE(run.out().find("final marking: finished"), std::string::npos) << run.out();
  sim::remove_world(cell);
}

}  // namespace
}  // namespace cellnet::test
