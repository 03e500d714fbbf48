// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Renders rectangular parts lying on a table as a camera would see them: anti-aliased edges (by
/// supersampling), sensor noise. The simulated camera and the detector's tests draw with it.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace cellnet::vision {

/// One part to draw, in pixels (same frame as PartDetection: top-left pixel's centre is (0, 0)).
struct RenderedPart {
  double x_px = 0;
  double y_px = 0;
  double angle_deg = 0;  ///< long edge from +x towards +y
  double length_px = 0;
  double width_px = 0;
};

/// How the scene looks.
struct RenderOptions {
  int width = 800;
  int height = 600;
  double table_grey = 50;   ///< the table's grey level
  double part_grey = 200;   ///< the parts' grey level
  double noise_sigma = 3;   ///< standard deviation of Gaussian sensor noise, grey levels
  int supersample = 4;      ///< samples per pixel along each axis, for anti-aliased edges
  std::uint64_t seed = 1;   ///< noise seed
};

/// Draws `parts` on an empty table; returns an 8-bit grey image. Allocates.
cv::Mat render_parts(const std::vector<RenderedPart>& parts, const RenderOptions& options = {});

}  // namespace cellnet::vision
