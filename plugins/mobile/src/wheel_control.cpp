// SPDX-License-Identifier: Apache-2.0
// Wheel motors, encoders, the PI wheel-velocity loop and the differential-drive kinematics.
#include "cellnet/mobile/wheel_control.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cellnet::mobile {

double WheelVelocityPi::update(double target, double measured, double dt) {
  const double error = target - measured;
  const double unclamped = kp_ * error + ki_ * (integral_ + error * dt);
  const double u = std::clamp(unclamped, -1.0, 1.0);
  // Anti-windup: integrate only while the drive is not pushed further into saturation.
  if (u == unclamped || (unclamped > 1.0) != (error > 0)) integral_ += error * dt;
  return u;
}

double WheelMotor::advance(double u, double dt) {
  if (stalled_) {
    speed_ = 0;
    return 0;
  }
  // Exact step of the first-order motor under constant drive over dt.
  const double target = params_.motor_gain_rad_s * u;
  speed_ = target + (speed_ - target) * std::exp(-dt / params_.motor_tau_s);
  const double turned = speed_ * dt;
  angle_ += turned;
  ticks_ = static_cast<std::int64_t>(std::floor(angle_ / (2 * std::numbers::pi) * params_.encoder_ticks_per_rev));
  return turned;
}

DifferentialDrive::DifferentialDrive(DriveParams params)
    : params_(params),
      motors_{WheelMotor(params_), WheelMotor(params_)},
      pi_{WheelVelocityPi(params_.kp, params_.ki), WheelVelocityPi(params_.kp, params_.ki)} {}

void DifferentialDrive::inverse_kinematics(double v, double w, double& left, double& right) const {
  // [v; w] = J [left; right] with J = r [1/2 1/2; -1/b 1/b]; the wheels' speeds are J^-1 [v; w].
  Eigen::Matrix2d jacobian;
  const double r = params_.wheel_radius_mm;
  const double b = params_.track_mm;
  jacobian << r / 2, r / 2, -r / b, r / b;
  const Eigen::Vector2d wheels = jacobian.inverse() * Eigen::Vector2d(v, w);
  left = wheels(0);
  right = wheels(1);
}

void DifferentialDrive::set_targets(double left, double right) {
  targets_[0] = left;
  targets_[1] = right;
}

void DifferentialDrive::set_stalled(bool stalled) {
  motors_[0].set_stalled(stalled);
  motors_[1].set_stalled(stalled);
}

void DifferentialDrive::halt() {
  set_targets(0, 0);
  pi_[0].reset();
  pi_[1].reset();
}

void DifferentialDrive::advance(double dt, Pose& pose) {
  const double period = params_.control_period_s;
  pending_s_ += dt;
  // Rounding must not drop a period: slices that add up to whole periods give every one of them.
  while (pending_s_ >= period * (1 - 1e-9)) {
    pending_s_ -= period;
    double turned[2];
    for (int i = 0; i < 2; ++i) {
      const double u = pi_[i].update(targets_[i], measured_[i], period);
      turned[i] = motors_[i].advance(u, period);
      // The encoder's speed over the last period, smoothed: whole ticks only, as a real encoder gives.
      const std::int64_t ticks = motors_[i].ticks();
      const double raw = static_cast<double>(ticks - last_ticks_[i]) * 2 * std::numbers::pi /
                         params_.encoder_ticks_per_rev / period;
      last_ticks_[i] = ticks;
      measured_[i] += params_.speed_filter * (raw - measured_[i]);
    }
    // Forward kinematics over the period: arc of the mean heading.
    const double ds = params_.wheel_radius_mm * (turned[0] + turned[1]) / 2;
    const double dtheta = params_.wheel_radius_mm * (turned[1] - turned[0]) / params_.track_mm;
    const double mid = pose.theta + dtheta / 2;
    pose.x += ds * std::cos(mid);
    pose.y += ds * std::sin(mid);
    pose.theta = wrap_angle(pose.theta + dtheta);
  }
}

}  // namespace cellnet::mobile
