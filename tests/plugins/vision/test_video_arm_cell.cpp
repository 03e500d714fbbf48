// SPDX-License-Identifier: Apache-2.0
// A camera that knows no part ids, with the arm: the vision device plays a video file through OpenCV's capture
// (`source: capture:FILE`), the arm grasps where the video shows each part (a pose with id 0) and loads it onto
// the mobile robot's tray, in a cell against the simulated world. The video is rendered here (OpenCV's
// VideoWriter, Motion JPEG in AVI) from the world the cell seeds: frame k shows the parts still at the station
// after k grasps, the last one a bare table.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cellnet/sim/world.hpp"
#include "cellnet/vision/part_renderer.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"
#include "vision_log.hpp"

namespace cellnet::test {
namespace {

// Identify; grasp and load while vision sees a part; go home when it sees none.
std::string net_text() {
  return "net: video_pick\nplaces:\n"
         "  - {id: ready, tokens: 1}\n"
         "  - {id: identify, action: {device: vision, command: IDENTIFY, timeout: 60}}\n"
         "  - {id: grasp, action: " + station_arm_action("GRASP", "grasp_part.prg") + "}\n"
         "  - {id: load, action: " + station_arm_action("LOAD", "load_part.prg") + "}\n"
         "  - {id: home, action: " + station_arm_action("HOME", "arm_home.prg") + "}\n"
         "  - {id: missed}\n  - {id: finished}\n"
         "transitions:\n"
         "  - {id: go, in: [ready], out: [identify], permissive: [start]}\n"
         "  - {id: seen, in: [identify], out: [grasp], permissive: [vision.parts_present]}\n"
         "  - {id: none_left, in: [identify], out: [home], inhibitive: [vision.parts_present]}\n"
         "  - {id: grasped, in: [grasp], out: [load]}\n"
         "  - {id: grasp_failed, in: [grasp], out: [missed], permissive: [\"failed:grasp\"]}\n"
         "  - {id: loaded, in: [load], out: [identify]}\n"
         "  - {id: homed, in: [home], out: [finished]}\n"
         "variables:\n"
         "  - {name: part_pose, doubles: 4, writer: vision}\n";
}

constexpr double PX_PER_MM = 2;  // the vision device's default calibration: the table fills 800 x 600 px

/// The parts a camera looking at `parts` would see, in pixels.
std::vector<vision::RenderedPart> in_pixels(const std::vector<sim::Part>& parts, double shift_mm) {
  std::vector<vision::RenderedPart> out;
  for (const auto& p : parts) {
    out.push_back({(p.x_mm + shift_mm) * PX_PER_MM - 0.5, p.y_mm * PX_PER_MM - 0.5, p.angle_deg,
                   p.length_mm * PX_PER_MM, p.width_mm * PX_PER_MM});
  }
  return out;
}

/// Writes the video of the station as the arm empties it, nearest the pick point (0, 0) first, each part
/// drawn `shift_mm` to the right of where it lies; returns the parts in the order the frames lose them.
std::vector<sim::Part> write_video(const std::filesystem::path& file, const sim::WorldState& world, double shift_mm) {
  std::vector<sim::Part> left(world.parts, world.parts + world.part_count);
  std::vector<sim::Part> order;
  cv::VideoWriter video(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5, cv::Size(800, 600), true);
  EXPECT_TRUE(video.isOpened()) << file;
  vision::RenderOptions look;
  for (;;) {
    ++look.seed;
    cv::Mat colour;
    cv::cvtColor(vision::render_parts(in_pixels(left, shift_mm), look), colour, cv::COLOR_GRAY2BGR);
    video.write(colour);
    if (left.empty()) break;
    const auto next = std::min_element(left.begin(), left.end(), [](const sim::Part& a, const sim::Part& b) {
      return std::hypot(a.x_mm, a.y_mm) < std::hypot(b.x_mm, b.y_mm);
    });
    order.push_back(*next);
    left.erase(next);
  }
  return order;
}

struct VideoRun {
  CommandResult result;
  sim::WorldState world;
  std::vector<sim::Part> order;
};

/// The cell of vision (playing the video) and arm, run to idle against a world of `parts` parts.
VideoRun run_video_cell(const std::string& tag, std::uint32_t parts, double shift_mm) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell(tag);
  sim::WorldState seeded;
  sim::World::seed(seeded, parts, 11);
  VideoRun run;
  // A shift goes towards the table's middle, so the part drawn elsewhere stays in the picture.
  if (parts > 0 && seeded.parts[0].x_mm > sim::table_width_mm / 2) shift_mm = -shift_mm;
  run.order = write_video(dir / "station.avi", seeded, shift_mm);
  write_file(dir, "net.yaml", net_text());
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) + "/lib]\n"
             "devices:\n"
             "  - {name: vision, plugin: vision, params: {source: 'capture:station.avi'}}\n"
             // The mobile robot stands at its floor origin: the floor frame puts its tray where station.pos
             // taught `mobile_tray`.
             "  - {name: arm, plugin: arm, params: {sim.floor: \"150 330 0 0 0 0\"}}\n"
             "autostart: true\nworld: {time_scale: 5, parts: " + std::to_string(parts) + ", seed: 11}\n");
  run.result = run_cellnet("run cell.yaml --until-idle", dir);
  std::string error;
  const auto world = sim::World::attach({{"cell", cell}}, error);
  if (world.attached()) run.world = world.snapshot();
  sim::remove_world(cell);
  return run;
}

TEST(VideoArmCell, TheArmGraspsEachPartWhereTheVideoShowsItAndLoadsItOntoTheTray) {
  const VideoRun run = run_video_cell("video-arm", 3, 0);
  const auto& r = run.result;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out << r.err;
  // Four looks (three parts, then a bare table), three grasps, three loads, home.
  EXPECT_NE(r.out.find("commands: arm 7, vision 4"), std::string::npos) << r.out;
  ASSERT_EQ(run.world.part_count, 3U);
  for (std::uint32_t i = 0; i < 3; ++i) EXPECT_EQ(run.world.parts[i].state, sim::PartState::ON_MOBILE) << "part " << i + 1;
  // Where the video showed each part, found with no id: within a pixel (0.5 mm) and a degree, in pick order.
  const auto poses = logged_poses(r.err);
  ASSERT_EQ(poses.size(), run.order.size()) << r.err;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].id, 0) << "a video cannot know which part is which";
    EXPECT_LE(std::hypot(poses[i].x_mm - run.order[i].x_mm, poses[i].y_mm - run.order[i].y_mm), 0.5) << i;
    EXPECT_LE(angle_error(poses[i].angle_deg, run.order[i].angle_deg), 1.0) << i;
  }
}

TEST(VideoArmCell, APartTheVideoShowsWhereTheWorldHasNoneIsMissed) {
  // The video shows the part 80 mm beside where it lies: the arm goes where the video says and closes empty.
  const VideoRun run = run_video_cell("video-miss", 1, 80);
  const auto& r = run.result;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: missed"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("nothing between the fingers"), std::string::npos) << r.err;
  ASSERT_EQ(run.world.part_count, 1U);
  EXPECT_EQ(run.world.parts[0].state, sim::PartState::AT_STATION);
}

}  // namespace
}  // namespace cellnet::test
