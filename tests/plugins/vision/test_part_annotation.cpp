// SPDX-License-Identifier: Apache-2.0
// What `cellnet vision detect --annotate` draws: each part's contour on the part's edge, a cross on its centre
// and a line along its long edge, on a colour copy of the image (issue 17, item 5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cellnet/vision/part_annotation.hpp"
#include "cellnet/vision/part_detector.hpp"
#include "cellnet/vision/part_renderer.hpp"

namespace cellnet::vision {
namespace {

bool has_colour(const cv::Mat& image, int x, int y, const cv::Scalar& colour) {
  const auto& p = image.at<cv::Vec3b>(y, x);
  return p[0] == colour[0] && p[1] == colour[1] && p[2] == colour[2];
}

class PartAnnotation : public ::testing::Test {
 protected:
  void SetUp() override {
    image_ = render_parts({part_});
    found_ = detect_parts(image_);
    ASSERT_EQ(found_.size(), 1U);
    sut_ = annotate_parts(image_, found_);
  }
  const RenderedPart part_{300, 200, 30, 120, 40};
  cv::Mat image_;
  PartDetections found_;
  cv::Mat sut_;
};

TEST_F(PartAnnotation, DrawsOnAColourCopyOfTheSameSizeAndLeavesTheImageAlone) {
  EXPECT_EQ(sut_.type(), CV_8UC3);
  EXPECT_EQ(sut_.size(), image_.size());
  EXPECT_EQ(image_.type(), CV_8UC1);
}

TEST_F(PartAnnotation, TheContourRunsAlongThePartsEdgeEveryPixelOfIt) {
  ASSERT_GT(found_[0].contour.size(), 200U);  // the perimeter of a 120 x 40 part is 320 px
  std::size_t drawn = 0;
  for (const auto& p : found_[0].contour) {
    if (has_colour(sut_, p.x, p.y, ANNOTATION_CONTOUR)) ++drawn;
  }
  // The centre cross, the angle line and the label may cross the outline in a few places.
  EXPECT_GT(drawn, found_[0].contour.size() * 9 / 10);
  for (const auto& p : found_[0].contour) {
    // On the edge: half a side from the centre across the part, at most half the diagonal along it.
    EXPECT_LT(std::hypot(p.x - part_.x_px, p.y - part_.y_px), std::hypot(60.0, 20.0) + 2.0);
  }
}

TEST_F(PartAnnotation, TheCentreIsCrossedAndTheAngleLineRunsAlongTheLongEdge) {
  EXPECT_TRUE(has_colour(sut_, 300, 200, ANNOTATION_CENTRE));
  // 40 px from the centre along 30 degrees: on the angle line, inside the part, away from cross and label.
  const double a = 30.0 * std::numbers::pi / 180.0;
  const int x = static_cast<int>(std::lround(300 - 40 * std::cos(a)));
  const int y = static_cast<int>(std::lround(200 - 40 * std::sin(a)));
  const auto& p = sut_.at<cv::Vec3b>(y, x);
  EXPECT_GT(p[0], 150) << "blue of the cyan line at " << x << "," << y;
  EXPECT_LT(p[2], 150) << "no red there: the line is cyan";
  // And not across it: 15 px from the centre at right angles is the bare part.
  const int ax = static_cast<int>(std::lround(300 - 15 * std::sin(a)));
  const int ay = static_cast<int>(std::lround(200 + 15 * std::cos(a)));
  const auto& q = sut_.at<cv::Vec3b>(ay, ax);
  EXPECT_EQ(q[0], q[2]) << "grey part at " << ax << "," << ay;
}

}  // namespace
}  // namespace cellnet::vision
