// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the vision device's frames come from: the seam between the device and a camera. A real camera is
// a CaptureSource (anything cv::VideoCapture opens); a folder of images stands in for one at a test rig;
// the simulated camera renders the simulated world's station table.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <opencv2/core/mat.hpp>

#include "camera_calibration.hpp"
#include "cellnet/plugin/device.hpp"

namespace cellnet::vision {

/// A camera, as the vision device uses it.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Takes one frame; false with `error` set when the camera gives none. Blocks for at most one frame time.
  virtual bool grab(cv::Mat& frame, std::string& error) = 0;
  /// The id of the part lying at (x_mm, y_mm) when the last frame was taken; 0 when the source cannot
  /// know (only a simulation knows which part is which).
  [[nodiscard]] virtual std::uint32_t part_id_at(double /*x_mm*/, double /*y_mm*/) const { return 0; }
};

/// The parameters make_frame_source reads (`source`, `camera.noise`, `camera.supersample`, `sim.empty_table`).
std::span<const plugin::ParamSpec> frame_source_parameters();

/// Makes the source the device parameters name (`source`: sim | dir:PATH | capture:N|URL|FILE, default sim for
/// backend sim, capture:0 otherwise); nullptr with `error` set when they are wrong. `params` are the device's
/// own (the simulated world reads `cell` and `world.*` there), `values` them read against its table.
std::unique_ptr<FrameSource> make_frame_source(const plugin::Params& params, const plugin::ParamValues& values,
                                               const CameraCalibration& calibration, std::string& error);

}  // namespace cellnet::vision
