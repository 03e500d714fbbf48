// SPDX-License-Identifier: Apache-2.0
// The vision plugin loaded as a real .so by `cellnet run`, in a cell of its own: it sees the simulated
// world's parts (or none), frames from a folder, and fails IDENTIFY when the camera gives no frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "cellnet/sim/world.hpp"
#include "cellnet/vision/part_renderer.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"
#include "vision_log.hpp"

namespace cellnet::test {
namespace {

// Identify once; the vision device's end status and parts_present choose the end place.
constexpr const char* IDENTIFY_NET = R"(net: identify_once
places:
  - {id: ready, tokens: 1}
  - id: identify
    action: {device: vision, command: IDENTIFY, timeout: 20}
  - seen
  - none
  - blind
transitions:
  - {id: look, in: [ready], out: [identify], permissive: [start]}
  - {id: found, in: [identify], out: [seen], permissive: [vision.parts_present]}
  - {id: nothing, in: [identify], out: [none], inhibitive: [vision.parts_present]}
  - {id: camera_fault, in: [identify], out: [blind], permissive: ["failed:identify"]}
)";

/// Writes the net and a cell whose vision device has `params` (YAML flow mapping entries); runs it to idle.
CommandResult run_vision_cell(const std::filesystem::path& dir, const std::string& tag, const std::string& params,
                              const std::string& world, const std::string& mode = "in_process") {
  write_file(dir, "identify.yaml", IDENTIFY_NET);
  write_file(dir, "cell.yaml",
             "cell: " + unique_cell(tag) + "\nnet: identify.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: vision, plugin: vision, mode: " + mode + ", params: {" + params +
                 "}}\nautostart: true\nworld: {" + world + "}\n");
  auto result = run_cellnet("run cell.yaml --until-idle", dir);
  sim::remove_world(unique_cell(tag));
  return result;
}

/// The part_pose the vision device logged for its last IDENTIFY.
std::optional<LoggedPose> logged_pose(const std::string& log) {
  const auto poses = logged_poses(log);
  if (poses.empty()) return std::nullopt;
  return poses.back();
}

TEST(VisionCell, TheSimulatedCameraSeesTheWorldsPartsAndPicksTheOneNearestThePickPoint) {
  const auto r = run_vision_cell(scratch_dir(), "vis-sees", "pick.x_mm: 400, pick.y_mm: 300", "parts: 4, seed: 9");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: seen"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("identified 4 parts"), std::string::npos) << r.err;
  // The world the cell seeded, recomputed: the part nearest (400, 300) mm is the one to take.
  sim::WorldState world;
  sim::World::seed(world, 4, 9);
  const sim::Part* nearest = nullptr;
  for (std::uint32_t i = 0; i < world.part_count; ++i) {
    const auto& p = world.parts[i];
    if (!nearest || std::hypot(p.x_mm - 400, p.y_mm - 300) < std::hypot(nearest->x_mm - 400, nearest->y_mm - 300)) {
      nearest = &p;
    }
  }
  const auto pose = logged_pose(r.err);
  ASSERT_TRUE(pose.has_value()) << r.err;
  EXPECT_EQ(pose->id, nearest->id);
  // 2 px/mm: the detector's 1 px is 0.5 mm.
  EXPECT_LE(std::hypot(pose->x_mm - nearest->x_mm, pose->y_mm - nearest->y_mm), 0.5) << r.err;
  EXPECT_LE(angle_error(pose->angle_deg, nearest->angle_deg), 1.0) << r.err;
}

TEST(VisionCell, InItsOwnProcessTheCameraSeesTheSameWorld) {
  const auto r = run_vision_cell(scratch_dir(), "vis-proc", "", "parts: 2, seed: 4", "process");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: seen"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("identified 2 parts"), std::string::npos) << r.err;
}

TEST(VisionCell, AnEmptyStationTableMeansNoPartsPresent) {
  const auto r = run_vision_cell(scratch_dir(), "vis-empty", "", "parts: 0");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: none"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("identified 0 parts"), std::string::npos) << r.err;
}

TEST(VisionCell, ACameraThatSeesNothingReportsNoPartsWhateverTheWorldHolds) {
  const auto r = run_vision_cell(scratch_dir(), "vis-blank", "sim.empty_table: true", "parts: 3");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: none"), std::string::npos) << r.out;
}

TEST(VisionCell, FramesFromAFolderAreConvertedToTableMillimetres) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "frames");
  // 4 px/mm, the table's origin at pixel (100, 50): a part at pixel (500.5, 250.25) is at (100.125, 50.0625) mm.
  ASSERT_TRUE(cv::imwrite((dir / "frames" / "a.png").string(),
                          vision::render_parts({{500.5, 250.25, 33.0, 160, 60}, {700, 500, 120, 160, 60}})));
  const auto r = run_vision_cell(dir, "vis-dir",
                                 "source: 'dir:frames', camera.px_per_mm: 4, camera.origin_x_px: 100, "
                                 "camera.origin_y_px: 50",
                                 "parts: 0");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: seen"), std::string::npos) << r.out;
  const auto pose = logged_pose(r.err);
  ASSERT_TRUE(pose.has_value()) << r.err;
  EXPECT_NEAR(pose->x_mm, 100.125, 0.25);
  EXPECT_NEAR(pose->y_mm, 50.0625, 0.25);
  EXPECT_LE(angle_error(pose->angle_deg, 33.0), 1.0);
  EXPECT_EQ(pose->id, 0);  // a folder of frames cannot know which part is which
}

TEST(VisionCell, ACameraWithoutFramesFailsTheCommand) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "no_frames");
  const auto r = run_vision_cell(dir, "vis-fail", "source: 'dir:no_frames'", "parts: 0");
  EXPECT_NE(r.out.find("final marking: blind"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("no image in the folder"), std::string::npos) << r.err;
}

TEST(VisionCell, ACaptureSourceThatCannotBeOpenedFailsTheCommand) {
  const auto dir = scratch_dir();
  write_file(dir, "not_a_video.avi", "these bytes are no video\n");
  const auto r = run_vision_cell(dir, "vis-cap", "source: 'capture:not_a_video.avi'", "parts: 0");
  EXPECT_NE(r.out.find("final marking: blind"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("capture:" + (dir / "not_a_video.avi").string() + ": the video file cannot be opened"),
            std::string::npos)
      << r.err;
}

TEST(VisionCell, AMissingVideoFileIsRefusedAtStartWithItsLine) {
  const auto r = run_vision_cell(scratch_dir(), "vis-novideo", "source: 'capture:no_such_video.avi'", "parts: 0");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  // The device's entry is line 5 of the cell file; `source` is its parameter there.
  EXPECT_NE(r.err.find("cell.yaml:5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("parameter 'source': capture:no_such_video.avi: no video file "), std::string::npos) << r.err;
}

TEST(VisionCell, AWrongSourceIsRefusedAtStart) {
  const auto r = run_vision_cell(scratch_dir(), "vis-bad", "source: 'webcam'", "parts: 0");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("`source` must be sim, dir:PATH or capture:N|URL"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
