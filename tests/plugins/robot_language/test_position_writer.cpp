// SPDX-License-Identifier: Apache-2.0
// Teach-in's writer: a taught position replaces its line or is appended, and the file keeps its comments,
// its other positions and its layout; what it writes reads back as the pose taught.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/position_writer.hpp"

namespace cellnet::robot {
namespace {

const std::string STATION =
    "# Position data of the station\n"
    "table        250.0 -200.0   0.0   0.0  0.0  0.0\n"
    "home         250.0    0.0 300.0   0.0  0.0  0.0   # where the arm rests\n"
    "\n"
    "hole         200.0  150.0  40.0   0.0  0.0  0.0  in table\n";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

void expect_pose(const PositionTable& table, const std::string& name, const Eigen::Isometry3d& want) {
  std::string error;
  const auto got = table.resolve(name, error);
  ASSERT_TRUE(got) << error;
  EXPECT_LT((got->translation() - want.translation()).norm(), 0.01);
  EXPECT_LT((got->linear() - want.linear()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(PositionWriter, ANewPositionIsAppendedAndEverythingElseStaysAsItWas) {
  const auto taught = pose(310.5, -20.25, 55, 0, 0, 30);
  const std::string out = with_position(STATION, "bin", taught, "");
  const auto before = lines_of(STATION);
  const auto after = lines_of(out);
  ASSERT_EQ(after.size(), before.size() + 1);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]);
  const auto parse = parse_positions(out, "station.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  expect_pose(parse.table, "bin", taught);
}

TEST(PositionWriter, ATaughtPositionReplacesItsLineAndKeepsItsComment) {
  const auto taught = pose(260, 5, 280, 0, 0, -45);
  const std::string out = with_position(STATION, "home", taught, "");
  const auto after = lines_of(out);
  ASSERT_EQ(after.size(), lines_of(STATION).size());
  EXPECT_EQ(after[0], "# Position data of the station");
  EXPECT_EQ(after[1], lines_of(STATION)[1]);
  EXPECT_EQ(after[2].rfind("home ", 0), 0u) << after[2];
  EXPECT_NE(after[2].find("# where the arm rests"), std::string::npos) << after[2];
  const auto parse = parse_positions(out, "station.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  expect_pose(parse.table, "home", taught);
}

TEST(PositionWriter, APositionInAFrameIsWrittenRelativeToIt) {
  const auto relative = pose(100, 50, 20, 0, 0, 90);
  const std::string out = with_position(STATION, "hole", relative, "table");
  const auto parse = parse_positions(out, "station.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  EXPECT_EQ(parse.table.taught().at("hole").frame, "table");
  expect_pose(parse.table, "hole", pose(250, -200, 0, 0, 0, 0) * relative);
}

TEST(PositionWriter, RecordPositionCreatesOrUpdatesTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("cellnet-teach-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "taught.pos").string();
  std::filesystem::remove(path);
  EXPECT_EQ(record_position(path, "a", pose(1, 2, 3, 0, 0, 0), ""), "");
  EXPECT_EQ(record_position(path, "b", pose(4, 5, 6, 0, 0, 0), ""), "");
  EXPECT_EQ(record_position(path, "a", pose(7, 8, 9, 0, 0, 0), ""), "");
  const auto parse = load_positions(path);
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  EXPECT_EQ(parse.table.taught().size(), 2u);
  expect_pose(parse.table, "a", pose(7, 8, 9, 0, 0, 0));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "no temporary file is left";
  EXPECT_NE(record_position((dir / "missing" / "x.pos").string(), "a", pose(0, 0, 0, 0, 0, 0), ""), "");
  std::filesystem::remove_all(dir);
}

TEST(PositionWriter, APrecisionPointIsWrittenInJointAnglesAndReadsBackAsOne) {
  // Taught again as joint angles where it stood (its comment kept), and a new one appended.
  const std::vector<double> rest = {0, 45.125, -135.5, 0, -89.375, 90.0015};
  const std::vector<double> over = {-12.25, 60, -150, 0.5, -80, 77.75};
  const std::string out = with_joints(with_joints(STATION, "home", rest), "over", over);
  const auto before = lines_of(STATION);
  const auto after = lines_of(out);
  ASSERT_EQ(after.size(), before.size() + 1);
  for (const std::size_t i : {0u, 1u, 3u, 4u}) EXPECT_EQ(after[i], before[i]);
  EXPECT_EQ(after[2].rfind("home         joints ", 0), 0u) << after[2];
  EXPECT_NE(after[2].find("# where the arm rests"), std::string::npos) << after[2];
  const auto parse = parse_positions(out, "station.pos");
  ASSERT_TRUE(parse.ok()) << format(parse.problems);
  EXPECT_EQ(parse.table.taught().count("home"), 0u) << "home is a precision point now, not a pose";
  for (const auto& [name, angles] : {std::pair{"home", rest}, std::pair{"over", over}}) {
    const JointPosition* point = parse.table.joints(name);
    ASSERT_NE(point, nullptr) << name;
    ASSERT_EQ(point->angles_deg.size(), 6u);
    for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(point->angles_deg[j], angles[j], 5e-4) << name << " j" << j + 1;
  }
  expect_pose(parse.table, "hole", pose(250, -200, 0, 0, 0, 0) * pose(200, 150, 40, 0, 0, 0));
}

}  // namespace
}  // namespace cellnet::robot
