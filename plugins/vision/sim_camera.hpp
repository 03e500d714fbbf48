// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated camera: renders the parts lying on the simulated world's station table.

#include "cellnet/sim/world.hpp"
#include "cellnet/vision/part_renderer.hpp"
#include "frame_source.hpp"

namespace cellnet::vision {

/// Renders the world's AT_STATION parts, anti-aliased, with sensor noise, as the calibrated camera sees them.
class SimCamera final : public FrameSource {
 public:
  /// `empty_table`: the camera sees no part whatever the world holds (a covered lens, a lighting fault).
  SimCamera(sim::World world, const CameraCalibration& calibration, RenderOptions look, bool empty_table);
  bool grab(cv::Mat& frame, std::string& error) override;
  [[nodiscard]] std::uint32_t part_id_at(double x_mm, double y_mm) const override;

 private:
  sim::World world_;
  CameraCalibration calibration_;
  RenderOptions look_;
  bool empty_table_;
  sim::WorldState seen_{};  ///< the world when the last frame was taken
};

}  // namespace cellnet::vision
