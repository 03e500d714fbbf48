// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The mobile robot's pose sensors in simulation: wheel encoders with a scale error and noise, a gyro
/// with drift and noise, and a camera that recognises landmarks within its range and field of view. They
/// read the simulated truth; the controller sees only what they report. Seeded: a run repeats exactly.

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "cellnet/mobile/geometry.hpp"
#include "cellnet/mobile/pose_estimator.hpp"

namespace cellnet::mobile {

/// How wrong the simulated sensors are.
struct PoseSensorNoise {
  double track_mm = 400;                 ///< distance between the wheels
  double encoder_scale_error = 0.003;    ///< the left wheel's encoder over-reads by this share, the right under-reads
  double encoder_mm_per_sqrt_mm = 0.3;   ///< random travel error per square root of the mm driven
  double gyro_drift_rad_s = 0.002;       ///< the gyro's drift at the start
  double gyro_drift_walk = 1e-4;         ///< and how it wanders (rad/s per square root of a second)
  double gyro_rad_s = 0.003;             ///< the gyro's rate noise
  double camera_range_mm = 3000;         ///< landmarks farther away are not recognised
  double camera_fov_rad = 1.2;           ///< nor ones outside this field of view (full angle)
  double range_mm = 10;                  ///< a sighting's range noise
  double bearing_rad = 0.01;             ///< and its bearing noise
};

/// What the wheels and the gyro reported over one step.
struct Odometry {
  double left_mm = 0;
  double right_mm = 0;
  double gyro_rad_s = 0;
};

/// The simulated sensors of one robot.
class SimulatedPoseSensors {
 public:
  SimulatedPoseSensors(PoseSensorNoise noise, std::uint32_t seed);
  /// The encoders and gyro over the true motion from `before` to `after` in `dt` s.
  Odometry odometry(const Pose& before, const Pose& after, double dt);
  /// The landmarks the camera recognises from the true pose `truth`, each with its noisy range and bearing.
  std::vector<Sighting> sightings(const Pose& truth, std::span<const Landmark> landmarks);

 private:
  PoseSensorNoise noise_;
  std::mt19937 random_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  double drift_;
};

}  // namespace cellnet::mobile
