// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The mobile robot's own estimate of its pose (paper section 4.3): dead reckoning from its wheel
/// encoders and gyro, corrected by landmarks its camera recognises, in an extended Kalman filter whose state
/// is the pose and the gyro's drift. Not thread-safe: one controller thread owns an estimator.

#include <Eigen/Core>

#include "cellnet/mobile/geometry.hpp"

namespace cellnet::mobile {

/// What the filter assumes of its sensors (standard deviations).
struct EstimatorNoise {
  double encoder_mm_per_sqrt_mm = 0.3;  ///< each wheel's travel: this times the square root of the mm driven
  double gyro_rad_s = 0.003;            ///< the gyro's rate noise
  double gyro_drift_walk = 1e-4;        ///< rad/s per square root of a second: how the drift wanders
  double range_mm = 10;                 ///< a landmark's range seen by the camera
  double bearing_rad = 0.01;            ///< and its bearing
  double start_mm = 5;                  ///< the start pose's uncertainty...
  double start_rad = 0.005;             ///< ...its heading's
  double start_drift_rad_s = 0.005;     ///< ...and the drift's before any landmark
};

/// A landmark at a known place on the floor (the world file's).
struct Landmark {
  int id = 0;
  Point at;
};

/// The camera's sighting of one landmark: range (mm) and bearing (radians from the heading, towards +y).
struct Sighting {
  int id = 0;
  double range_mm = 0;
  double bearing_rad = 0;
};

/// An estimator's state as plain numbers, to keep it where the robot's memory is (the simulated world).
struct EstimateMemory {
  bool valid = false;           ///< false: nothing estimated yet
  double state[4] = {};         ///< x mm, y mm, theta rad, gyro drift rad/s
  double covariance[16] = {};   ///< row-major
};

/// State (x mm, y mm, theta rad, gyro drift rad/s) and its covariance.
class PoseEstimator {
 public:
  /// Starts at `start` with the uncertainty `noise` gives.
  explicit PoseEstimator(Pose start, EstimatorNoise noise = {});
  /// Goes on from `memory` (which must be valid).
  PoseEstimator(const EstimateMemory& memory, EstimatorNoise noise);
  /// The state to go on from later.
  [[nodiscard]] EstimateMemory memory() const;

  /// Dead reckoning over `dt` s: the wheels' travel (mm, encoders) and the gyro's rate (rad/s).
  void predict(double left_mm, double right_mm, double gyro_rad_s, double dt);
  /// Corrects with one sighting of `landmark`; false when the sighting is too far from what the estimate
  /// expects (a misrecognised landmark) and is left out.
  bool correct(const Landmark& landmark, const Sighting& sighting);

  /// The estimated pose.
  [[nodiscard]] Pose pose() const { return {x_(0), x_(1), x_(2)}; }
  /// The estimated gyro drift (rad/s).
  [[nodiscard]] double gyro_drift() const { return x_(3); }
  /// The state's covariance.
  [[nodiscard]] const Eigen::Matrix4d& covariance() const { return p_; }
  /// One standard deviation of the position along its worst direction (mm).
  [[nodiscard]] double position_sigma_mm() const;
  /// One standard deviation of the heading (rad).
  [[nodiscard]] double heading_sigma_rad() const { return std::sqrt(p_(2, 2)); }

 private:
  EstimatorNoise noise_;
  Eigen::Vector4d x_;
  Eigen::Matrix4d p_;
};

}  // namespace cellnet::mobile
