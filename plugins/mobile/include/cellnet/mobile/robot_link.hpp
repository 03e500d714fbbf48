// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The seam between the supervisor side of the mobile robot (its trajectory and tracking controllers'
/// endpoints) and the robot itself: setpoints go up, pose reports come down. The simulation backend is a
/// radio with latency and loss in front of a simulated robot; a real backend carries the same messages over
/// the robot's radio modem or serial line.

#include <cstdint>
#include <optional>

#include "cellnet/mobile/geometry.hpp"

namespace cellnet::mobile {

/// What the robot is asked to do.
enum class MotionMode : std::uint8_t {
  HOLD = 0,   ///< stand still
  TRACK = 1,  ///< drive to `target` (target tracking controller on board)
  TURN = 2,   ///< turn in place by `turn_rad`
};

/// A setpoint sent to the robot. The robot acts on the newest `id` it has received.
struct Setpoint {
  std::uint32_t id = 0;
  MotionMode mode = MotionMode::HOLD;
  Point target;
  double tolerance_mm = 40;
  double turn_rad = 0;
};

/// How the robot's motion towards its setpoint stands.
enum class MotionState : std::uint8_t {
  IDLE = 0,
  MOVING = 1,
  REACHED = 2,
  BLOCKED = 3,      ///< the infrared sensors see an obstacle ahead within the stopping distance
  NO_PROGRESS = 4,  ///< the wheels are driven but the robot does not get closer
};

/// Number of infrared range sensors around the robot's front.
inline constexpr int infrared_count = 5;

/// A report from the robot: its pose as it estimates it and the state of the setpoint it follows.
struct Report {
  double time = 0;  ///< the robot's clock when measured
  Pose pose;        ///< the robot's estimate (never the truth: a real robot does not know it)
  double position_sigma_mm = 0;  ///< the estimate's uncertainty: one standard deviation, worst direction
  double heading_sigma_rad = 0;  ///< and its heading's
  double camera_clear_mm = 0;    ///< how far ahead the camera sees the path clear (the visual blockage sensor)
  std::uint32_t setpoint_id = 0;
  MotionState state = MotionState::IDLE;
  double infrared_mm[infrared_count] = {};  ///< ranges from the robot's edge, at infrared_angles
};

/// Directions of the infrared sensors relative to the heading.
inline constexpr double infrared_angles[infrared_count] = {-0.8, -0.35, 0.0, 0.35, 0.8};

/// The link to one robot. @note One thread (the device's) calls it.
class RobotLink {
 public:
  virtual ~RobotLink() = default;
  /// Sends a setpoint (it may be lost on the way; senders repeat until a report echoes it).
  virtual void send(const Setpoint& setpoint, double now) = 0;
  /// Advances the link (and, in simulation, the robot) to `now`.
  virtual void advance(double now) = 0;
  /// The next report that has arrived by now, if any.
  virtual std::optional<Report> receive(double now) = 0;
};

}  // namespace cellnet::mobile
