// SPDX-License-Identifier: Apache-2.0
#include "cellnet/vision/part_annotation.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cellnet::vision {

cv::Mat annotate_parts(const cv::Mat& image, const PartDetections& parts) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartDetection& p = parts[i];
    std::vector<std::vector<cv::Point>> outline(1);
    for (const auto& q : p.contour) outline[0].emplace_back(q.x, q.y);
    if (!outline[0].empty()) cv::polylines(out, outline, true, ANNOTATION_CONTOUR, 1, cv::LINE_8);
    const cv::Point centre(static_cast<int>(std::lround(p.x_px)), static_cast<int>(std::lround(p.y_px)));
    const double radians = p.angle_deg * std::numbers::pi / 180.0;
    const cv::Point2d along(std::cos(radians) * p.length_px / 2, std::sin(radians) * p.length_px / 2);
    cv::line(out, cv::Point2d(p.x_px, p.y_px) - along, cv::Point2d(p.x_px, p.y_px) + along, ANNOTATION_ANGLE, 1,
             cv::LINE_AA);
    cv::drawMarker(out, centre, ANNOTATION_CENTRE, cv::MARKER_CROSS, 9, 1);
    char label[48];
    std::snprintf(label, sizeof label, "%zu: %.1f deg", i + 1, p.angle_deg);
    cv::putText(out, label, centre + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, ANNOTATION_ANGLE, 1,
                cv::LINE_AA);
  }
  return out;
}

}  // namespace cellnet::vision
