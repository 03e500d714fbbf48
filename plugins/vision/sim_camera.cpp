// SPDX-License-Identifier: Apache-2.0
#include "sim_camera.hpp"

#include <cmath>

namespace cellnet::vision {

SimCamera::SimCamera(sim::World world, const CameraCalibration& calibration, RenderOptions look, bool empty_table)
    : world_(std::move(world)), calibration_(calibration), look_(look), empty_table_(empty_table) {
  look_.width = static_cast<int>(std::lround(sim::table_width_mm * calibration_.px_per_mm));
  look_.height = static_cast<int>(std::lround(sim::table_depth_mm * calibration_.px_per_mm));
}

bool SimCamera::grab(cv::Mat& frame, std::string& /*error*/) {
  seen_ = world_.snapshot();
  std::vector<RenderedPart> parts;
  for (std::uint32_t i = 0; i < seen_.part_count && !empty_table_; ++i) {
    const sim::Part& p = seen_.parts[i];
    if (p.state != sim::PartState::AT_STATION) continue;
    parts.push_back({calibration_.x_px(p.x_mm), calibration_.y_px(p.y_mm), p.angle_deg,
                     p.length_mm * calibration_.px_per_mm, p.width_mm * calibration_.px_per_mm});
  }
  ++look_.seed;  // fresh noise in every frame
  frame = render_parts(parts, look_);
  return true;
}

std::uint32_t SimCamera::part_id_at(double x_mm, double y_mm) const {
  std::uint32_t id = 0;
  double best = 5.0;  // mm: a detection farther than this from every part is nobody's
  for (std::uint32_t i = 0; i < seen_.part_count; ++i) {
    const sim::Part& p = seen_.parts[i];
    if (p.state != sim::PartState::AT_STATION) continue;
    const double d = std::hypot(p.x_mm - x_mm, p.y_mm - y_mm);
    if (d < best) {
      best = d;
      id = p.id;
    }
  }
  return id;
}

}  // namespace cellnet::vision
