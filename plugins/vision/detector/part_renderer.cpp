// SPDX-License-Identifier: Apache-2.0
// Renders parts by drawing them at `supersample` times the resolution and averaging each block of
// samples into one pixel: every edge pixel gets the fraction of it the part covers, as a lens and a
// sensor's pixel area do.
#include "cellnet/vision/part_renderer.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cellnet::vision {

cv::Mat render_parts(const std::vector<RenderedPart>& parts, const RenderOptions& options) {
  const int s = std::max(1, options.supersample);
  cv::Mat fine(options.height * s, options.width * s, CV_8U, cv::Scalar(options.table_grey));
  constexpr int SHIFT = 8;  // fractional bits of the polygon's corners
  const double unit = 1 << SHIFT;
  for (const auto& p : parts) {
    const double a = p.angle_deg * std::numbers::pi / 180.0;
    const double ux = std::cos(a) * p.length_px / 2;
    const double uy = std::sin(a) * p.length_px / 2;
    const double vx = -std::sin(a) * p.width_px / 2;
    const double vy = std::cos(a) * p.width_px / 2;
    std::vector<cv::Point> corners;
    for (auto [su, sv] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
      // Pixel i's centre is at i and spans [i - 0.5, i + 0.5]: its samples' centres are at i - 0.5 + (k + 0.5) / s.
      const double x = (p.x_px + su * ux + sv * vx + 0.5) * s - 0.5;
      const double y = (p.y_px + su * uy + sv * vy + 0.5) * s - 0.5;
      corners.emplace_back(static_cast<int>(std::lround(x * unit)), static_cast<int>(std::lround(y * unit)));
    }
    cv::fillConvexPoly(fine, corners, cv::Scalar(options.part_grey), cv::LINE_8, SHIFT);
  }
  cv::Mat image;
  cv::resize(fine, image, cv::Size(options.width, options.height), 0, 0, cv::INTER_AREA);
  if (options.noise_sigma > 0) {
    cv::Mat noisy;
    image.convertTo(noisy, CV_32F);
    cv::Mat noise(noisy.size(), CV_32F);
    cv::RNG rng(options.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    noisy += noise;
    noisy.convertTo(image, CV_8U);  // saturating
  }
  return image;
}

}  // namespace cellnet::vision
