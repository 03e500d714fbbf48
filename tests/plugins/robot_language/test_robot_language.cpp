// SPDX-License-Identifier: Apache-2.0
// The robot language: every statement, every error, position data and frames, and the programs in nets/.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/program.hpp"
#include "test_paths.hpp"

namespace cellnet::robot {
namespace {

Program parse_ok(const std::string& text) {
  auto parse = parse_program(text, "p.prg");
  EXPECT_TRUE(parse.ok()) << format(parse.problems);
  return parse.program.value_or(Program{});
}

std::string problems(const std::string& text) { return format(parse_program(text, "p.prg").problems); }

TEST(RobotLanguage, EveryStatementParses) {
  const auto p = parse_ok(
      "# a comment line\n"
      "MOVE home\n"
      "moves part   # keywords are not case-sensitive\n"
      "MOVEC via end CENTRE\n"
      "MOVEC via end\n"
      "APPRO part 50\n"
      "APPROS part 20.5\n"
      "DEPART 30\n"
      "DEPARTS 40\n"
      "OPEN\nCLOSE\nGRASP\nGRASP 15\nRELEASE\nRELEASE 25\n"
      "FRAME f = table * TRANS(10, 0, 0, 0, 0, 90) * INV(home)\n"
      "FRAME g = FRAME(a, b, c)\n"
      "SPEED 50\nDELAY 1.5\nCONTINUE\nSTOP\n");
  ASSERT_EQ(p.statements.size(), 20u);
  EXPECT_EQ(p.statements[0].op, Op::MOVE);
  EXPECT_EQ(p.statements[0].line, 2);
  EXPECT_EQ(p.statements[1].op, Op::MOVES);
  EXPECT_EQ(p.statements[2].orientation, ArcOrientation::CENTRE);
  EXPECT_EQ(p.statements[3].orientation, ArcOrientation::FIXED);
  EXPECT_EQ(p.statements[2].positions[1].name, "end");
  EXPECT_DOUBLE_EQ(*p.statements[5].number, 20.5);
  EXPECT_FALSE(p.statements[10].number.has_value());
  EXPECT_DOUBLE_EQ(*p.statements[11].number, 15);
  const auto& frame = p.statements[14];
  EXPECT_EQ(frame.frame_name, "f");
  ASSERT_EQ(frame.frame.terms.size(), 3u);
  EXPECT_EQ(frame.frame.terms[1].literal.size(), 6u);
  EXPECT_TRUE(frame.frame.terms[2].inverse);
  EXPECT_EQ(p.statements[15].frame.kind, FrameExpr::Kind::THREE_POINTS);
  EXPECT_EQ(p.statements[19].op, Op::STOP);
}

TEST(RobotLanguage, UnknownStatementIsReportedWithItsColumnAndAHint) {
  EXPECT_EQ(problems("MOVE a\n  DEPRT 30\n"), "p.prg:2:3: unknown statement 'DEPRT' (did you mean 'DEPART'?)\n");
}

TEST(RobotLanguage, EveryBadLineIsReportedAtOnce) {
  const auto text = problems(
      "MOVE\n"             // missing position
      "APPRO part x\n"     // bad number
      "SPEED 150\n"        // out of range
      "DELAY -1\n"
      "OPEN now\n"         // extra word
      "MOVEC a b SIDEWAYS\n"
      "FRAME f table\n"    // missing '='
      "FRAME f = a + b\n"
      "FRAME f = TRANS(1, 2)\n"
      "FRAME f = FRAME(a, b)\n"
      "MOVE 3d\n");
  EXPECT_NE(text.find("p.prg:1:5: MOVE needs 1 argument, got 0"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:2:12: expected a distance in mm, got 'x'"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:3:7: expected a percentage"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:4:7: expected a number of seconds >= 0, got '-1'"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:5:6: unexpected 'now' after OPEN"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:6:11: MOVEC orientation must be FIXED or CENTRE"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:7:7: expected a frame name, got 'f table'"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:8:13: expected '*' between frame terms, got '+'"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:9:11: TRANS(x, y, z, roll, pitch, yaw) takes 6 numbers, got 2"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:10:17: FRAME(origin, on_x, in_xy) takes 3 positions, got 2"), std::string::npos) << text;
  EXPECT_NE(text.find("p.prg:11:6: expected a position name, got '3d'"), std::string::npos) << text;
  EXPECT_FALSE(parse_program("MOVE\n", "p.prg").ok());
}

TEST(RobotLanguage, MissingFileIsAProblemNotACrash) {
  const auto parse = load_program("/nonexistent/x.prg");
  ASSERT_FALSE(parse.ok());
  EXPECT_EQ(format(parse.problems), "/nonexistent/x.prg: cannot read the sequence program\n");
}

TEST(RobotLanguage, CanonicalTextRoundTrips) {
  const auto p = parse_ok("APPRO part 50\nmovec a b centre\nFRAME f = INV(a) * TRANS(1, 2, 3, 0, 0, 45)\n"
                          "FRAME g = FRAME(a, b, c)\nGRASP 12\nCONTINUE\n");
  const std::string text = to_text(p);
  EXPECT_EQ(text, "APPRO part 50\nMOVEC a b CENTRE\nFRAME f = INV(a) * TRANS(1, 2, 3, 0, 0, 45)\n"
                  "FRAME g = FRAME(a, b, c)\nGRASP 12\nCONTINUE\n");
  EXPECT_EQ(to_text(parse_ok(text)), text);
}

TEST(PositionData, TaughtPositionsResolveThroughTheirFrames) {
  const auto parse = parse_positions("table 100 200 0 0 0 90\n"
                                     "corner 10 0 5 0 0 0 in table\n"
                                     "tip 0 0 1 0 0 0 in corner   # frames chain\n",
                                     "s.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  std::string error;
  const auto corner = parse.table.resolve("corner", error);
  ASSERT_TRUE(corner) << error;
  // The table is turned 90 degrees: its x runs along the base's y.
  EXPECT_NEAR(corner->translation().x(), 100, 1e-9);
  EXPECT_NEAR(corner->translation().y(), 210, 1e-9);
  EXPECT_NEAR(corner->translation().z(), 5, 1e-9);
  const auto tip = parse.table.resolve("tip", error);
  ASSERT_TRUE(tip);
  EXPECT_NEAR(tip->translation().z(), 6, 1e-9);
  EXPECT_NEAR(pose_numbers(*tip)[5], 90, 1e-9);
}

TEST(PositionData, EveryBadLineIsReported) {
  const auto text = format(parse_positions("a 1 2 3\n"
                                           "b 1 2 3 0 0 x\n"
                                           "9c 1 2 3 0 0 0\n"
                                           "d 1 2 3 0 0 0 in nowhere\n"
                                           "a 0 0 0 0 0 0\n"
                                           "e 0 0 0 0 0 0 in f\nf 0 0 0 0 0 0 in e\n"
                                           "g 0 0 0 0 0 0 on a\n",
                                           "s.pos")
                               .problems);
  EXPECT_NE(text.find("s.pos:1:8: position 'a' needs x y z roll pitch yaw (mm, degrees), got 3 numbers"),
            std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:2:13: expected a number, got 'x'"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:3:1: expected a position name, got '9c'"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:4:18: no frame 'nowhere' in this file"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:6:18: position 'e' is relative to itself"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:8:15: after the six numbers only 'in FRAME' may follow"), std::string::npos) << text;
}

TEST(PositionData, PrecisionPointsAreJointAnglesThatResolveOnlyThroughTheArmsKinematics) {
  auto parse = parse_positions("ready joints 0 -30 60 0 45 10   # a precision point\nhome 250 0 300 0 0 0\n", "j.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  const JointPosition* ready = parse.table.joints("ready");
  ASSERT_NE(ready, nullptr);
  EXPECT_EQ(ready->angles_deg, (std::vector<double>{0, -30, 60, 0, 45, 10}));
  EXPECT_EQ(ready->line, 1);
  EXPECT_EQ(parse.table.joints("home"), nullptr);
  EXPECT_TRUE(parse.table.has("ready"));
  EXPECT_EQ(parse.table.taught().count("ready"), 0U);  // the writers of x y z lines leave it alone
  std::string error;
  EXPECT_FALSE(parse.table.resolve("ready", error));
  EXPECT_EQ(error, "position 'ready' is given in joint angles, and this arm has no joints to turn them into a pose "
                   "(a Cartesian arm)");
  // With kinematics (here: joint 1 turns a 100 mm arm about z) it is a pose like any other.
  parse.table.set_joints_to_pose([](const std::vector<double>& q, std::string&) {
    return std::optional<Eigen::Isometry3d>(pose(0, 0, 0, 0, 0, q[0]) * pose(100, 0, 0, 0, 0, 0));
  });
  parse.table.teach_joints({"turned", {90, 0, 0, 0, 0, 0}, 3, 1});
  const auto turned = parse.table.resolve("turned", error);
  ASSERT_TRUE(turned) << error;
  EXPECT_NEAR(turned->translation().y(), 100, 1e-9);
}

TEST(PositionData, EveryBadPrecisionPointIsReported) {
  const auto text = format(parse_positions("a joints 1 2 3 4 5\n"
                                           "b joints 1 2 3 4 5 x\n"
                                           "c joints 1 2 3 4 5 6 7\n"
                                           "d 0 0 0 0 0 0\nd joints 0 0 0 0 0 0\n"
                                           "e joints 0 0 0 0 0 0\nf 1 0 0 0 0 0 in e\n",
                                           "s.pos")
                               .problems);
  EXPECT_NE(text.find("s.pos:1:19: position 'a' in joints needs six joint angles j1 ... j6 (degrees), got 5"),
            std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:2:20: expected a joint angle in degrees, got 'x'"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:3:22: position 'c' in joints needs six joint angles j1 ... j6 (degrees), got 7"),
            std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:5:1: position 'd' is taught twice (first on line 4)"), std::string::npos) << text;
  EXPECT_NE(text.find("s.pos:7:18: frame 'e' is given in joint angles"), std::string::npos) << text;
}

TEST(PositionData, ThreePointFrameAndProductsAreEvaluated) {
  auto parse = parse_positions("o 10 0 0 0 0 0\nx 20 0 0 0 0 0\ny 10 5 0 0 0 0\n", "s.pos");
  ASSERT_TRUE(parse.ok());
  const auto program = parse_ok("FRAME f = FRAME(o, y, x)\nFRAME g = o * TRANS(0, 0, 5, 0, 0, 0) * INV(o)\n");
  std::string error;
  const auto f = parse.table.evaluate(program.statements[0].frame, error);
  ASSERT_TRUE(f) << error;
  EXPECT_NEAR(f->translation().x(), 10, 1e-9);
  // x towards y's point (+y of the base), the xy plane through x's point: z points down.
  EXPECT_NEAR((f->rotation() * Eigen::Vector3d::UnitX()).y(), 1, 1e-9);
  EXPECT_NEAR((f->rotation() * Eigen::Vector3d::UnitZ()).z(), -1, 1e-9);
  const auto g = parse.table.evaluate(program.statements[1].frame, error);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->translation().z(), 5, 1e-9);
  EXPECT_NEAR(g->translation().x(), 0, 1e-9);
  const auto collinear = parse_ok("FRAME h = FRAME(o, x, x)\n");
  EXPECT_FALSE(parse.table.evaluate(collinear.statements[0].frame, error));
  EXPECT_NE(error.find("lie on one line"), std::string::npos);
}

TEST(PositionData, MissingPositionIsReportedWithAHint) {
  auto parse = parse_positions("home 0 0 0 0 0 0\ntable 0 0 0 0 0 0\n", "s.pos");
  const auto program = parse_ok("MOVE hme\nAPPRO part 10\nFRAME t2 = table * TRANS(0, 0, 1, 0, 0, 0)\nMOVE t2\n");
  const auto missing = format(check_positions(program, parse.table, {"part"}));
  EXPECT_EQ(missing, "p.prg:1:6: no position 'hme' in the position data (did you mean 'home'?)\n");
}

// Every program an arm place of nets/ names parses, and names only positions of its position data.
TEST(RobotLanguage, EveryArmProgramOfTheNetsParsesAndItsPositionsExist) {
  const std::regex action(R"(device: arm, command: \w+, program: ([^,]+), positions: ([^,}]+))");
  std::set<std::string> checked;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::source_path("nets"))) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, action)) continue;
      const auto dir = entry.path().parent_path();
      const std::string program_path = (dir / m[1].str()).lexically_normal().string();
      const auto program = load_program(program_path);
      ASSERT_TRUE(program.ok()) << format(program.problems);
      const auto positions = load_positions((dir / m[2].str()).string());
      ASSERT_TRUE(positions.ok()) << format(positions.problems);
      EXPECT_EQ(format(check_positions(*program.program, positions.table, {"part"})), "");
      EXPECT_EQ(to_text(*parse_program(to_text(*program.program), "again").program), to_text(*program.program));
      checked.insert(program_path);
    }
  }
  // grasp, load, home, drill and deburr.
  EXPECT_GE(checked.size(), 5u);
}

}  // namespace
}  // namespace cellnet::robot
