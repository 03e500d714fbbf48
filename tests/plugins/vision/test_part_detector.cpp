// SPDX-License-Identifier: Apache-2.0
// The part detector on rendered images whose poses are known: several parts, every rotation, sensor noise,
// anti-aliased edges. Requirement (issue 6): centre within 1 px, angle within 1 degree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "cellnet/vision/part_detector.hpp"
#include "cellnet/vision/part_renderer.hpp"

namespace cellnet::vision {
namespace {

/// Difference of two angles of period `period` degrees, in [0, period / 2].
double angle_error(double a, double b, double period = 180.0) {
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

/// The detection nearest to `part`'s centre.
const PartDetection* nearest(const PartDetections& found, const RenderedPart& part) {
  const PartDetection* best = nullptr;
  double best_d = 1e18;
  for (const auto& d : found) {
    const double dist = std::hypot(d.x_px - part.x_px, d.y_px - part.y_px);
    if (dist < best_d) {
      best_d = dist;
      best = &d;
    }
  }
  return best;
}

/// The parts found in a `width` x `height` image of `part` alone, with the default noise.
PartDetections detect_alone(const RenderedPart& part, int width, int height, std::uint64_t seed = 1) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.seed = seed;
  return detect_parts(render_parts({part}, options));
}

TEST(PartDetector, FindsOnePartAtEveryRotationWithinOnePixelAndOneDegree) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  double worst_centre = 0;
  double worst_angle = 0;
  for (double angle = 0; angle < 180; angle += 2.5) {
    const RenderedPart part{320 + jitter(random), 240 + jitter(random), angle, 120, 60};
    const auto found = detect_alone(part, 640, 480, static_cast<std::uint64_t>(angle * 10) + 1);
    ASSERT_EQ(found.size(), 1U) << "angle " << angle;
    worst_centre = std::max(worst_centre, std::hypot(found[0].x_px - part.x_px, found[0].y_px - part.y_px));
    worst_angle = std::max(worst_angle, angle_error(found[0].angle_deg, angle));
    EXPECT_GE(found[0].angle_deg, 0.0);
    EXPECT_LT(found[0].angle_deg, 180.0);
    EXPECT_FALSE(found[0].square);
    EXPECT_NEAR(found[0].length_px, 120, 3);
    EXPECT_NEAR(found[0].width_px, 60, 3);
  }
  EXPECT_LE(worst_centre, 1.0);
  EXPECT_LE(worst_angle, 1.0);
}

TEST(PartDetector, FindsSeveralPartsInOneNoisyImage) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> angle(0, 180);
  std::uniform_real_distribution<double> jitter(-6, 6);
  for (int image = 0; image < 10; ++image) {
    std::vector<RenderedPart> parts;
    for (int row = 0; row < 2; ++row) {
      for (int column = 0; column < 3; ++column) {
        parts.push_back({130.0 + 270 * column + jitter(random), 150.0 + 300 * row + jitter(random), angle(random),
                         90 + jitter(random), 40 + jitter(random)});
      }
    }
    RenderOptions options;
    options.noise_sigma = 6;
    options.seed = static_cast<std::uint64_t>(image) + 100;
    const auto found = detect_parts(render_parts(parts, options));
    ASSERT_EQ(found.size(), parts.size()) << "image " << image;
    for (const auto& p : parts) {
      const auto* d = nearest(found, p);
      ASSERT_NE(d, nullptr);
      EXPECT_LE(std::hypot(d->x_px - p.x_px, d->y_px - p.y_px), 1.0) << "image " << image;
      EXPECT_LE(angle_error(d->angle_deg, p.angle_deg), 1.0) << "image " << image << " true " << p.angle_deg;
    }
  }
}

TEST(PartDetector, ReportsPartsInReadingOrder) {
  const auto found = detect_parts(render_parts({{600, 400, 10, 80, 30}, {200, 400, 20, 80, 30}, {400, 100, 30, 80, 30}}));
  ASSERT_EQ(found.size(), 3U);
  EXPECT_NEAR(found[0].y_px, 100, 1);
  EXPECT_NEAR(found[1].x_px, 200, 1);
  EXPECT_NEAR(found[2].x_px, 600, 1);
}

TEST(PartDetector, SmallPartsStillMeetTheAccuracy) {
  // 2 px/mm: a 30 x 15 mm part is 60 x 30 px; test smaller still, 24 x 12 px.
  for (double angle = 1; angle < 180; angle += 13) {
    const RenderedPart part{200.3, 150.7, angle, 24, 12};
    const auto found = detect_alone(part, 400, 300);
    ASSERT_EQ(found.size(), 1U);
    EXPECT_LE(std::hypot(found[0].x_px - part.x_px, found[0].y_px - part.y_px), 1.0);
    EXPECT_LE(angle_error(found[0].angle_deg, angle), 1.0) << angle;
  }
}

TEST(PartDetector, SquarePartsReportAnEdgeAngleModuloNinety) {
  for (double angle = 0; angle < 180; angle += 11) {
    const auto found = detect_alone({320, 240, angle, 70, 70}, 640, 480);
    ASSERT_EQ(found.size(), 1U);
    EXPECT_TRUE(found[0].square);
    EXPECT_GE(found[0].angle_deg, 0.0);
    EXPECT_LT(found[0].angle_deg, 90.0);
    EXPECT_LE(angle_error(found[0].angle_deg, angle, 90.0), 1.0) << angle;
    EXPECT_LE(std::hypot(found[0].x_px - 320, found[0].y_px - 240), 1.0);
  }
}

TEST(PartDetector, IgnoresBlobsBelowTheMinimumArea) {
  cv::Mat image = render_parts({{300, 300, 45, 100, 50}});
  // Dust: 3 x 3 px specks.
  for (int i = 0; i < 20; ++i) cv::rectangle(image, cv::Rect(40 + 35 * i, 40, 3, 3), cv::Scalar(200), cv::FILLED);
  DetectorOptions options;
  options.min_area_px = 50;
  EXPECT_EQ(detect_parts(image, options).size(), 1U);
  options.min_area_px = 1;
  EXPECT_EQ(detect_parts(image, options).size(), 21U);
}

TEST(PartDetector, FindsDarkPartsOnABrightTable) {
  RenderOptions options;
  options.table_grey = 210;
  options.part_grey = 40;
  const auto found = detect_parts(render_parts({{250.4, 310.2, 133, 110, 45}}, options));
  ASSERT_EQ(found.size(), 1U);
  EXPECT_LE(std::hypot(found[0].x_px - 250.4, found[0].y_px - 310.2), 1.0);
  EXPECT_LE(angle_error(found[0].angle_deg, 133), 1.0);
}

TEST(PartDetector, SeesNoPartOnAnEmptyTable) {
  EXPECT_TRUE(detect_parts(render_parts({})).empty());
  EXPECT_TRUE(detect_parts(cv::Mat()).empty());
}

TEST(PartDetector, IgnoresAPartCutOffByTheImageBorder) {
  const auto found = detect_parts(render_parts({{10, 300, 0, 100, 40}, {400, 300, 0, 100, 40}}));
  ASSERT_EQ(found.size(), 1U);
  EXPECT_NEAR(found[0].x_px, 400, 1);
}

TEST(PartDetector, AFixedThresholdWorksToo) {
  DetectorOptions options;
  options.threshold = 120;
  options.polarity = Polarity::BRIGHT;
  const auto found = detect_parts(render_parts({{333.3, 222.2, 77, 90, 30}}), options);
  ASSERT_EQ(found.size(), 1U);
  EXPECT_LE(angle_error(found[0].angle_deg, 77), 1.0);
}

}  // namespace
}  // namespace cellnet::vision
