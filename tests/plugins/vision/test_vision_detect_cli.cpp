// SPDX-License-Identifier: Apache-2.0
// `cellnet vision detect` on image files written to disk, driven as a user drives it.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cellnet/vision/part_renderer.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

using vision::RenderedPart;

double angle_error(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(VisionDetectCli, JsonListsEveryImageWithItsPartsInPixels) {
  const auto dir = scratch_dir();
  const std::vector<std::vector<RenderedPart>> scenes{
      {{200.3, 150.8, 12.5, 100, 40}, {520.6, 390.1, 101.0, 80, 30}},
      {{400.0, 300.0, 170.2, 120, 50}},
      {},
  };
  std::string args = "vision detect --json";
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    vision::RenderOptions look;
    look.seed = i + 3;
    const std::string path = (dir / ("scene" + std::to_string(i) + ".png")).string();
    ASSERT_TRUE(cv::imwrite(path, vision::render_parts(scenes[i], look)));
    args += " '" + path + "'";
  }
  const auto r = run_cellnet(args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  ASSERT_TRUE(report.is_array());
  ASSERT_EQ(report.size(), scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    EXPECT_NE(report[i]["image"].get<std::string>().find("scene" + std::to_string(i) + ".png"), std::string::npos);
    const auto& parts = report[i]["parts"];
    ASSERT_EQ(parts.size(), scenes[i].size()) << r.out;
    for (const auto& truth : scenes[i]) {
      bool matched = false;
      for (const auto& p : parts) {
        if (std::hypot(p["x"].get<double>() - truth.x_px, p["y"].get<double>() - truth.y_px) > 1.0) continue;
        EXPECT_LE(angle_error(p["angle_deg"].get<double>(), truth.angle_deg), 1.0) << p.dump();
        matched = true;
      }
      EXPECT_TRUE(matched) << "no detection within 1 px of (" << truth.x_px << ", " << truth.y_px << "): " << r.out;
    }
  }
}

TEST(VisionDetectCli, TextOutputCountsTheParts) {
  const auto dir = scratch_dir();
  const std::string path = (dir / "one.png").string();
  ASSERT_TRUE(cv::imwrite(path, vision::render_parts({{300, 200, 45, 90, 30}})));
  const auto r = run_cellnet("vision detect '" + path + "'", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("one.png: 1 part"), std::string::npos) << r.out;
}

TEST(VisionDetectCli, AnUnreadableImageIsRefusedNamingTheFile) {
  const auto dir = scratch_dir();
  const std::string bad = write_file(dir, "not_an_image.png", "this is text, not a PNG\n");
  const auto r = run_cellnet("vision detect '" + bad + "' missing.png", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad + ": error: not an image OpenCV can read"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.png: error: no such image file"), std::string::npos) << r.err;
}

TEST(VisionDetectCli, AnnotateWritesTheImageWithWhatWasFoundDrawnOnIt) {
  const auto dir = scratch_dir();
  const std::string path = (dir / "one.png").string();
  ASSERT_TRUE(cv::imwrite(path, vision::render_parts({{300, 200, 45, 90, 30}})));
  const auto r = run_cellnet("vision detect one.png --annotate seen.png", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("drawn on seen.png"), std::string::npos) << r.out;
  const cv::Mat seen = cv::imread((dir / "seen.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(seen.empty());
  ASSERT_EQ(seen.channels(), 3);
  EXPECT_EQ(seen.cols, 800);
  const auto& centre = seen.at<cv::Vec3b>(200, 300);
  EXPECT_TRUE(centre[0] == 0 && centre[1] == 0 && centre[2] == 255) << "the red cross on the centre";
  // Two images, or a file OpenCV cannot write, are refused.
  EXPECT_EQ(run_cellnet("vision detect one.png one.png --annotate seen.png", dir).exit_code, 2);
  const auto bad = run_cellnet("vision detect one.png --annotate seen.nothing", dir);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("seen.nothing: error: cannot write the annotated image"), std::string::npos) << bad.err;
}

TEST(VisionDetectCli, UsageErrorsExitTwo) {
  const auto dir = scratch_dir();
  EXPECT_EQ(run_cellnet("vision detect", dir).exit_code, 2);
  EXPECT_EQ(run_cellnet("vision", dir).exit_code, 2);
  EXPECT_EQ(run_cellnet("vision detect x.png --threshold 400", dir).exit_code, 2);
}

}  // namespace
}  // namespace cellnet::test
