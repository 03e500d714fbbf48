// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pixels to millimetres on the station table: the camera looks straight down, its image axes along the
// table's (x right, y down), so the map is a scale and an offset. Angles are the same in both frames.

namespace cellnet::vision {

/// The camera's view of the table.
struct CameraCalibration {
  double px_per_mm = 2;
  /// Pixel coordinates of the table's origin (its top-left corner). Pixel centres are whole numbers, so
  /// with the table filling the image the origin is the top-left pixel's corner, (-0.5, -0.5).
  double origin_x_px = -0.5;
  double origin_y_px = -0.5;

  [[nodiscard]] double x_mm(double x_px) const { return (x_px - origin_x_px) / px_per_mm; }
  [[nodiscard]] double y_mm(double y_px) const { return (y_px - origin_y_px) / px_per_mm; }
  [[nodiscard]] double x_px(double x_mm) const { return x_mm * px_per_mm + origin_x_px; }
  [[nodiscard]] double y_px(double y_mm) const { return y_mm * px_per_mm + origin_y_px; }
};

}  // namespace cellnet::vision
