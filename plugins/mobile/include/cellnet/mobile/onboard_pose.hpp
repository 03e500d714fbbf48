// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The mobile robot's on-board pose estimation in simulation (paper section 4.3): each control period
/// the simulated encoders and gyro read the true motion and the estimator predicts; every camera period the
/// landmarks the camera recognises correct it. The robot's controllers steer by the estimate; only the
/// sensors read the truth. Not thread-safe: the one device thread that runs the robot owns it.

#include <cstdint>
#include <string>
#include <vector>

#include "cellnet/mobile/pose_estimator.hpp"
#include "cellnet/mobile/simulated_pose_sensors.hpp"

namespace cellnet::mobile {

/// How the robot senses its own pose: its sensors' noise, what its filter assumes, the landmarks it knows.
struct PoseSensing {
  PoseSensorNoise sensors;
  EstimatorNoise filter;
  std::vector<Landmark> landmarks;  ///< known positions on the floor (the world's); none: dead reckoning only
  std::uint32_t seed = 1;           ///< of the sensors' noise
  double camera_period_s = 0.2;     ///< how often the camera looks for landmarks
};

/// The landmarks of the built-in floor (OccupancyMap::default_floor): nine marks along the carrying route.
[[nodiscard]] const std::vector<Landmark>& default_landmarks();

/// Reads `text` (`X,Y;X,Y;...` in mm; ids 1, 2, ... in that order; `none` for no landmarks) into `out`;
/// false with `error` set when it is not that.
bool parse_landmarks(const std::string& text, std::vector<Landmark>& out, std::string& error);

/// The robot's estimator and its simulated pose sensors.
class OnBoardPose {
 public:
  explicit OnBoardPose(PoseSensing sensing);

  /// The pose the robot believes it has: the estimate in `memory`, or `truth` before there is one (a robot
  /// is told where it starts).
  [[nodiscard]] static Pose believed(const EstimateMemory& memory, const Pose& truth);
  /// One control period at time `now`: the true motion from `before` to `after` in `dt` s, as the sensors
  /// report it, goes into the estimate in `memory`. Standing still (both encoders count nothing) the
  /// estimate is held: the gyro's drift is not integrated while the wheels rest.
  void update(const Pose& before, const Pose& after, double dt, double now, EstimateMemory& memory);

  [[nodiscard]] const PoseSensing& sensing() const { return sensing_; }

 private:
  PoseSensing sensing_;
  SimulatedPoseSensors sensors_;
  double next_sighting_s_ = -1;
};

}  // namespace cellnet::mobile
