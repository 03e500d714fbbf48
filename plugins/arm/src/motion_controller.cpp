// SPDX-License-Identifier: Apache-2.0
#include "cellnet/arm/motion_controller.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace cellnet::arm {

MotionController::MotionController(ServoBackend& servo, ArmLimits limits, MotionSettings settings)
    : servo_(servo), limits_(limits), settings_(settings) {
  setpoint_.position = servo_.positions();
}

std::string MotionController::start(const Segment& segment, bool blend) {
  for (std::size_t i = 0; i < axis_count; ++i) {
    const AxisLimits& l = limits_.axes[i];
    if (segment.end()[i] < l.min || segment.end()[i] > l.max) {
      std::ostringstream out;
      out << "target " << axis_names[i] << " = " << segment.end()[i] << " is outside the axis' travel [" << l.min
          << ", " << l.max << "]";
      state_ = MotionState::FAILED;
      failure_ = out.str();
      return failure_;
    }
  }
  if (const std::string refused = check_path(segment); !refused.empty()) {
    state_ = MotionState::FAILED;
    failure_ = refused;
    return failure_;
  }
  // The corner speed: what the controller can brake, with the planned share of the slowest axis'
  // acceleration, within blend_mm of the corner as it turns into the next segment.
  double braking = 1e18;
  for (const auto& l : limits_.axes) braking = std::min(braking, planned_acceleration_share * l.max_acceleration);
  segment_ = blend ? segment.continuing(std::sqrt(2 * braking * settings_.blend_mm)) : segment;
  blend_ = blend;
  elapsed_ = 0;
  state_ = MotionState::MOVING;
  failure_.clear();
  return {};
}

std::string MotionController::check_path(const Segment& segment) const {
  // Samples a few millimetres apart: an articulated arm's singularity or reach boundary is refused before
  // the arm moves, not found on the way.
  constexpr double sample_mm = 5;
  constexpr int max_samples = 400;
  const Eigen::Vector3d span(segment.end()[0] - segment.start()[0], segment.end()[1] - segment.start()[1],
                             segment.end()[2] - segment.start()[2]);
  const double length = segment.kind() == PathKind::CIRCULAR ? M_PI * segment.radius() * 2 : span.norm();
  // A joint-interpolated path bows away from its chord: sample it densely whatever the chord's length.
  const int samples = segment.kind() == PathKind::JOINT ? max_samples / 2
                                                        : std::clamp(static_cast<int>(length / sample_mm), 8, max_samples);
  // The target first: a target out of reach is refused as such, not for the singularity on the way to it.
  for (int i = 0; i < samples; ++i) {
    const int k = i == 0 ? samples : i;
    const AxisVector p = segment.at(segment.duration() * k / samples).position;
    if (std::string why = servo_.check_pose(p); !why.empty()) {
      std::ostringstream out;
      out << (k == samples ? "target" : "the path at") << " (" << p[0] << ", " << p[1] << ", " << p[2] << ", "
          << p[3] << ") is " << why;
      return out.str();
    }
  }
  return {};
}

void MotionController::hold() {
  setpoint_.position = servo_.positions();
  setpoint_.velocity = {};
  segment_.reset();
  state_ = MotionState::DONE;
}

void MotionController::fail(const std::string& why) {
  state_ = MotionState::FAILED;
  failure_ = why;
  servo_.halt();
  // The next motion starts where the arm stopped, not where the set-point had run ahead to: planned from
  // the old set-point, it would begin with the whole following error (found by a slip followed by HOME).
  setpoint_.position = servo_.positions();
  setpoint_.velocity = {};
  segment_.reset();
}

void MotionController::step(double dt) {
  carry_ += dt;
  while (carry_ >= settings_.control_period_s) {
    carry_ -= settings_.control_period_s;
    control_tick();
  }
}

void MotionController::control_tick() {
  const double dt = settings_.control_period_s;
  const AxisVector q = servo_.positions();
  if (!segment_) {
    // Idle, done or failed: hold the last set-point (a failed motion stays halted where it stopped).
    if (state_ == MotionState::FAILED) return;
    AxisVector u{};
    for (std::size_t i = 0; i < axis_count; ++i) u[i] = settings_.gain_across * (setpoint_.position[i] - q[i]);
    servo_.command(u, dt);
    return;
  }
  elapsed_ += dt;
  setpoint_ = segment_->at(elapsed_);
  z_acceleration_ = (setpoint_.velocity[2] - last_z_velocity_) / dt;
  last_z_velocity_ = setpoint_.velocity[2];
  AxisVector e{};
  for (std::size_t i = 0; i < axis_count; ++i) e[i] = setpoint_.position[i] - q[i];
  const Eigen::Vector3d error(e[0], e[1], e[2]);
  if (error.norm() > settings_.max_following_error_mm) {
    std::ostringstream out;
    out << "following error of " << error.norm() << " mm (more than " << settings_.max_following_error_mm
        << "): the arm is blocked or overloaded";
    return fail(out.str());
  }
  // Fig. 15: the path's speed is fed forward; on a straight path the error along the main coordinate
  // and the error across it are compensated with their own gains.
  Eigen::Vector3d correction = settings_.gain_across * error;
  if (segment_->kind() == PathKind::STRAIGHT && segment_->direction().norm() > 0) {
    const Eigen::Vector3d& t = segment_->direction();
    const Eigen::Vector3d along = error.dot(t) * t;
    correction = settings_.gain_along * along + settings_.gain_across * (error - along);
  }
  AxisVector u{};
  for (int i = 0; i < 3; ++i) u[i] = setpoint_.velocity[i] + correction[i];
  u[3] = setpoint_.velocity[3] + settings_.gain_across * e[3];
  servo_.command(u, dt);
  if (servo_.fault_axis() >= 0) {
    return fail(servo_.fault_text());
  }
  const AxisVector now = servo_.positions();
  const AxisVector v = servo_.velocities();
  const AxisVector& target = segment_->end();
  const double distance = Eigen::Vector3d(target[0] - now[0], target[1] - now[1], target[2] - now[2]).norm();
  const double yaw_error = std::abs(target[3] - now[3]);
  const bool finished = elapsed_ >= segment_->duration();
  if (blend_ && finished && distance <= settings_.blend_mm) {
    state_ = MotionState::DONE;
    setpoint_.position = target;
    setpoint_.velocity = {};
    segment_.reset();
    return;
  }
  if (finished && distance <= settings_.tolerance_mm && yaw_error <= settings_.tolerance_deg &&
      Eigen::Vector3d(v[0], v[1], v[2]).norm() <= settings_.settle_speed) {
    state_ = MotionState::DONE;
    setpoint_.position = target;
    setpoint_.velocity = {};
    segment_.reset();
    return;
  }
  const double allowed = settings_.time_factor * segment_->duration() + settings_.time_margin_s;
  if (elapsed_ > allowed) {
    std::ostringstream out;
    out << "time exceeded: the tool is still " << distance << " mm and " << yaw_error
        << " degrees from the target after " << elapsed_ << " s (allowed " << allowed << " s)";
    fail(out.str());
  }
}

}  // namespace cellnet::arm
