// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The lowest loop of the mobile robot (paper section 4.3): each wheel's motor with its encoder, the
/// PI wheel-velocity controller on the encoder's measurement, and the differential-drive kinematics.

#include <cstdint>

#include "cellnet/mobile/geometry.hpp"

namespace cellnet::mobile {

/// The robot's build and its wheel loop's tuning.
struct DriveParams {
  double wheel_radius_mm = 50;
  double track_mm = 300;             ///< distance between the wheels
  double motor_gain_rad_s = 12;      ///< wheel speed at full drive (u = 1)
  double motor_tau_s = 0.08;         ///< the motor's time constant
  double encoder_ticks_per_rev = 2048;
  double control_period_s = 0.005;   ///< the PI loop's fixed rate
  double kp = 0.13;                  ///< drive per rad/s of error
  double ki = 1.6;                   ///< drive per rad of integrated error
  double speed_filter = 0.5;         ///< weight of a new encoder speed in the low-pass filter
};

/// PI wheel-velocity controller with anti-windup: the drive saturates at +-1 and the integral stops growing.
class WheelVelocityPi {
 public:
  WheelVelocityPi(double kp, double ki) : kp_(kp), ki_(ki) {}
  /// The drive in [-1, 1] for one control period of `dt` seconds.
  double update(double target_rad_s, double measured_rad_s, double dt);
  void reset() { integral_ = 0; }

 private:
  double kp_;
  double ki_;
  double integral_ = 0;
};

/// One wheel: a first-order motor and an incremental encoder (whole ticks only).
class WheelMotor {
 public:
  explicit WheelMotor(const DriveParams& params) : params_(params) {}
  /// Advances the motor by dt under drive u; returns the angle turned (rad).
  double advance(double u, double dt);
  /// Encoder count so far.
  [[nodiscard]] std::int64_t ticks() const { return ticks_; }
  /// The true wheel speed (for tests; the controller sees only ticks).
  [[nodiscard]] double true_speed() const { return speed_; }
  /// Blocks the wheel (a stalled motor: a fault scenario).
  void set_stalled(bool stalled) { stalled_ = stalled; }

 private:
  DriveParams params_;  // a copy: the drive that owns the motor may be moved
  double speed_ = 0;
  double angle_ = 0;
  std::int64_t ticks_ = 0;
  bool stalled_ = false;
};

/// Both wheels under PI control at the fixed control rate, moving a pose.
class DifferentialDrive {
 public:
  explicit DifferentialDrive(DriveParams params = {});
  /// Wheel speeds (rad/s) for a tangent velocity v (mm/s) and angular velocity w (rad/s): inverse kinematics.
  void inverse_kinematics(double v, double w, double& left, double& right) const;
  /// Sets the wheel speed targets, rad/s.
  void set_targets(double left, double right);
  /// Runs the loop for `dt` seconds in fixed control periods (the remainder carries over), moving `pose`.
  void advance(double dt, Pose& pose);
  /// The encoders' filtered speeds, rad/s.
  [[nodiscard]] double measured_left() const { return measured_[0]; }
  [[nodiscard]] double measured_right() const { return measured_[1]; }
  [[nodiscard]] const WheelMotor& left() const { return motors_[0]; }
  [[nodiscard]] const WheelMotor& right() const { return motors_[1]; }
  [[nodiscard]] const DriveParams& params() const { return params_; }
  /// Stalls both wheels (fault) or frees them.
  void set_stalled(bool stalled);
  /// Targets zero, integrators cleared.
  void halt();

 private:
  DriveParams params_;
  WheelMotor motors_[2];
  WheelVelocityPi pi_[2];
  double targets_[2] = {0, 0};
  double measured_[2] = {0, 0};
  std::int64_t last_ticks_[2] = {0, 0};
  double pending_s_ = 0;
};

}  // namespace cellnet::mobile
