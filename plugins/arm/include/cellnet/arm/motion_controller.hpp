// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Trajectory tracking in the task coordinate system (paper Fig. 15): feed-forward of the path's
/// speed along its main coordinate, errors in the other coordinates compensated, at a fixed control rate;
/// a motion ends within tolerance of its target, or fails on a limit, a following error or a time-out.

#include <optional>
#include <string>

#include "cellnet/arm/servo.hpp"
#include "cellnet/arm/trajectory.hpp"

namespace cellnet::arm {

/// Gains, tolerances and time limits of the tracking controller.
struct MotionSettings {
  double control_period_s = 0.002;     ///< the controller's fixed rate (500 Hz)
  double gain_along = 20;              ///< 1/s: position error along a straight path
  double gain_across = 40;             ///< 1/s: error across it (and on every axis of other paths)
  double tolerance_mm = 0.5;           ///< a stopping motion ends when the tool is this close...
  double tolerance_deg = 0.5;          ///< ...and the wrist this close
  double settle_speed = 5;             ///< ...and slower than this (mm/s)
  double blend_mm = 5;                 ///< a continuing motion hands over this close to its end
  double max_following_error_mm = 30;  ///< farther from the set-point is a fault (a collision, a stall)
  double time_factor = 2;              ///< a motion may take this many times its planned duration...
  double time_margin_s = 1;            ///< ...plus this
};

/// What a motion is doing.
enum class MotionState { IDLE, MOVING, DONE, FAILED };

/// Runs one segment at a time on a servo backend.
class MotionController {
 public:
  MotionController(ServoBackend& servo, ArmLimits limits, MotionSettings settings = {});

  /// Starts `segment`; with `blend` it ends as soon as the tool is within `blend_mm` of the end (the next
  /// segment continues from there, turning into its direction). Returns the refusal ("" when started):
  /// a target outside the axes' travel, or a point of the path the servo cannot reach (ServoBackend::check_pose).
  std::string start(const Segment& segment, bool blend);
  /// Stops following the segment and holds the tool where it is (RELEASE found contact).
  void hold();
  /// Advances by `dt` seconds of cell time, in fixed control periods (the rest carries over).
  void step(double dt);

  /// What the motion is doing.
  [[nodiscard]] MotionState state() const { return state_; }
  /// Why the motion failed ("" when it did not).
  [[nodiscard]] const std::string& failure() const { return failure_; }
  /// Measured pose.
  [[nodiscard]] AxisVector pose() const { return servo_.positions(); }
  /// The set-point now.
  [[nodiscard]] const Setpoint& setpoint() const { return setpoint_; }
  /// Acceleration of the set-point's z (mm/s^2), for the hand's load.
  [[nodiscard]] double z_acceleration() const { return z_acceleration_; }
  /// The limits the controller plans with.
  [[nodiscard]] const ArmLimits& limits() const { return limits_; }
  /// The arm's joints for joint-interpolated motions, or nullptr (a Cartesian arm).
  [[nodiscard]] const JointSpace* joint_space() const { return servo_.joint_space(); }
  /// Gains, tolerances, time limits.
  [[nodiscard]] const MotionSettings& settings() const { return settings_; }

 private:
  void control_tick();
  [[nodiscard]] std::string check_path(const Segment& segment) const;
  void fail(const std::string& why);

  ServoBackend& servo_;
  ArmLimits limits_;
  MotionSettings settings_;
  std::optional<Segment> segment_;
  bool blend_ = false;
  MotionState state_ = MotionState::IDLE;
  std::string failure_;
  Setpoint setpoint_;
  double elapsed_ = 0;
  double carry_ = 0;
  double last_z_velocity_ = 0;
  double z_acceleration_ = 0;
};

}  // namespace cellnet::arm
