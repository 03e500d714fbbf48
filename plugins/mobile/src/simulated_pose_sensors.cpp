// SPDX-License-Identifier: Apache-2.0
#include "cellnet/mobile/simulated_pose_sensors.hpp"

#include <cmath>

namespace cellnet::mobile {

SimulatedPoseSensors::SimulatedPoseSensors(PoseSensorNoise noise, std::uint32_t seed)
    : noise_(noise), random_(seed), drift_(noise.gyro_drift_rad_s) {}

Odometry SimulatedPoseSensors::odometry(const Pose& before, const Pose& after, double dt) {
  const double turn = wrap_angle(after.theta - before.theta);
  // The travel along the mid-step heading: the arc's length to within the step's tiny turn.
  const double mid = before.theta + turn / 2;
  const double d = (after.x - before.x) * std::cos(mid) + (after.y - before.y) * std::sin(mid);
  const double half_track = noise_.track_mm / 2;
  const double left = d - turn * half_track;
  const double right = d + turn * half_track;
  const auto wheel = [&](double travel, double scale) {
    return travel * scale + noise_.encoder_mm_per_sqrt_mm * std::sqrt(std::abs(travel)) * unit_(random_);
  };
  drift_ += noise_.gyro_drift_walk * std::sqrt(dt) * unit_(random_);
  return {wheel(left, 1 + noise_.encoder_scale_error), wheel(right, 1 - noise_.encoder_scale_error),
          turn / dt + drift_ + noise_.gyro_rad_s * unit_(random_)};
}

std::vector<Sighting> SimulatedPoseSensors::sightings(const Pose& truth, std::span<const Landmark> landmarks) {
  std::vector<Sighting> seen;
  for (const auto& l : landmarks) {
    const double range = distance({truth.x, truth.y}, l.at);
    const double bearing = wrap_angle(std::atan2(l.at.y - truth.y, l.at.x - truth.x) - truth.theta);
    if (range > noise_.camera_range_mm || std::abs(bearing) > noise_.camera_fov_rad / 2) continue;
    seen.push_back({l.id, range + noise_.range_mm * unit_(random_), bearing + noise_.bearing_rad * unit_(random_)});
  }
  return seen;
}

}  // namespace cellnet::mobile
