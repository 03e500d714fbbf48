// SPDX-License-Identifier: Apache-2.0
// Sequence programs to VAL II, and `cellnet translate` as a user runs it.
#include <gtest/gtest.h>

#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/val_translator.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::robot {
namespace {

std::string val_of(const std::string& text) {
  auto parse = parse_program(text, "p.prg");
  EXPECT_TRUE(parse.ok()) << format(parse.problems);
  const auto out = to_val(*parse.program, "p");
  EXPECT_TRUE(out.ok()) << format(out.problems);
  return out.text;
}

TEST(ValTranslator, EveryStatementWithAnEquivalentMapsToIt) {
  const auto text = val_of("MOVE home\nMOVES mobile_tray\nAPPRO part 50\nAPPROS part 20\nDEPART 30\nDEPARTS 40\n"
                           "OPEN\nCLOSE\nGRASP\nSPEED 50\nDELAY 1.5\nCONTINUE\nSTOP\n"
                           "FRAME f = table * INV(home) * TRANS(10, 20, 30, 0, 0, 90)\nFRAME g = FRAME(a, b, c)\n");
  EXPECT_EQ(text.substr(0, 13), ".PROGRAM p()\n");
  for (const char* line : {"    MOVE home\n", "    MOVES mobile.tray\n", "    APPRO part, 50\n", "    APPROS part, 20\n",
                           "    DEPART 30\n", "    DEPARTS 40\n", "    OPENI\n", "    CLOSEI\n", "    SPEED 50\n",
                           "    DELAY 1.5\n", "    ENABLE CP\n", "    DISABLE CP\n",
                           "    SET f = table:INVERSE(home):TRANS(10, 20, 30, 90, 0, 0)\n",
                           "    SET g = FRAME(a, b, c, a)\n", ".END\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << " missing from\n" << text;
  }
}

TEST(ValTranslator, StatementsWithoutAnEquivalentBecomeACommentedNearestInstruction) {
  const auto text = val_of("GRASP 15\nRELEASE 30\n");
  EXPECT_NE(text.find("    ; GRASP 15 N: VAL II's hand closes with its own fixed force\n    CLOSEI\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("VAL II has no contact sensing; the hand opens where it is\n    OPENI\n"), std::string::npos) << text;
}

TEST(ValTranslator, CircularMotionIsRefusedWithItsLine) {
  auto parse = parse_program("MOVE a\nMOVEC b c CENTRE\n", "arc.prg");
  const auto out = to_val(*parse.program, "arc");
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(format(out.problems).substr(0, 39), "arc.prg:2:1: MOVEC has no VAL II equiva");
}

TEST(ValTranslator, PositionsGivenInJointAnglesBecomePrecisionPointsAndTheOthersStayTransformations) {
  auto program = parse_program("MOVE ready\nAPPRO over_part 50\nMOVES over_part\nMOVES ready\nDEPART 20\n", "p.prg");
  ASSERT_TRUE(program.ok()) << format(program.problems);
  auto positions = parse_positions("ready joints 0 -30.5 60 0 45 10\nover_part 400 0 100 0 0 0\n", "p.pos");
  ASSERT_TRUE(positions.ok()) << format(positions.problems);
  const auto out = to_val(*program.program, "p", &positions.table);
  ASSERT_TRUE(out.ok()) << format(out.problems);
  // The precision point is defined once, before the first motion, and every motion to it names it with '#'.
  const auto defined = out.text.find("    POINT #ready = #PPOINT(0, -30.5, 60, 0, 45, 10)\n");
  ASSERT_NE(defined, std::string::npos) << out.text;
  EXPECT_EQ(out.text.find("    POINT", defined + 1), std::string::npos) << out.text;
  EXPECT_LT(defined, out.text.find("    MOVE #ready\n")) << out.text;
  for (const char* line : {"    APPRO over.part, 50\n", "    MOVES over.part\n", "    MOVES #ready\n", "    DEPART 20\n"}) {
    EXPECT_NE(out.text.find(line), std::string::npos) << line << " missing from\n" << out.text;
  }
  // Without the position data every position is a transformation, as before.
  EXPECT_NE(to_val(*program.program, "p").text.find("    MOVE ready\n"), std::string::npos);
}

TEST(ValTranslator, AFrameMadeOfAPrecisionPointIsRefusedWithItsColumn) {
  auto program = parse_program("FRAME f = table * ready\n", "f.prg");
  ASSERT_TRUE(program.ok()) << format(program.problems);
  auto positions = parse_positions("ready joints 0 0 0 0 45 0\ntable 250 -200 0 0 0 0\n", "f.pos");
  const auto out = to_val(*program.program, "f", &positions.table);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(format(out.problems).substr(0, 59), "f.prg:1:19: 'ready' is given in joint angles (a VAL II prec");
}

TEST(TranslateCli, AnArticulatedArmsProgramTranslatesWithItsPositionData) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "tour.prg", "SPEED 50\nMOVE ready\nMOVES above\nMOVE ready\n");
  test::write_file(dir, "tour.pos", "# the PUMA's ready pose\nready joints 0 -45 180 0 45 0\nabove 400 0 200 0 0 0\n");
  auto r = test::run_cellnet("translate tour.prg --to val --positions tour.pos", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("    POINT #ready = #PPOINT(0, -45, 180, 0, 45, 0)\n    SPEED 50\n    MOVE #ready\n"
                       "    MOVES above\n    MOVE #ready\n"),
            std::string::npos)
      << r.out;
  test::write_file(dir, "bad.pos", "ready joints 0 -45 180\n");
  r = test::run_cellnet("translate tour.prg --to val --positions bad.pos", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.pos:1:23: error: position 'ready' in joints needs six joint angles j1 ... j6 (degrees), got 3\n");
}

TEST(TranslateCli, WritesTheValProgramOfANetsProgram) {
  const auto dir = test::scratch_dir();
  const auto r = test::run_cellnet("translate " + test::source_path("nets/programs/grasp_part.prg") +
                                       " --to val -o grasp.v2",
                                   dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto text = test::read_all(dir / "grasp.v2");
  EXPECT_EQ(text.substr(0, 22), ".PROGRAM grasp.part()\n");
  EXPECT_NE(text.find("    APPRO part, 50\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    MOVES part\n"), std::string::npos) << text;
}

TEST(TranslateCli, EveryArmProgramOfTheNetsTranslates) {
  const auto dir = test::scratch_dir();
  for (const char* name : {"grasp_part", "load_part", "arm_home", "drill", "deburr"}) {
    const auto r = test::run_cellnet("translate " + test::source_path(std::string("nets/programs/") + name + ".prg") +
                                         " --to val",
                                     dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find(".END\n"), std::string::npos) << name;
  }
}

TEST(TranslateCli, BadProgramExitsOneWithFileAndLine) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "bad.prg", "MOVE home\nGRAP\n");
  const auto r = test::run_cellnet("translate bad.prg --to val", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.prg:2:1: error: unknown statement 'GRAP' (did you mean 'GRASP'?)\n");
  test::write_file(dir, "arc.prg", "MOVEC a b\n");
  EXPECT_EQ(test::run_cellnet("translate arc.prg --to val", dir).exit_code, 1);
}

TEST(TranslateCli, UnknownTargetLanguageIsAUsageError) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "p.prg", "MOVE home\n");
  EXPECT_EQ(test::run_cellnet("translate p.prg --to karel", dir).exit_code, 2);
}

}  // namespace
}  // namespace cellnet::robot
