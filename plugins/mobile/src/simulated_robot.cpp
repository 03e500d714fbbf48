// SPDX-License-Identifier: Apache-2.0
// The robot's on-board controllers in simulation: target tracking and turning in place on the estimated pose,
// sensing the true floor, stopping.
#include "cellnet/mobile/simulated_robot.hpp"

#include <algorithm>
#include <cmath>

namespace cellnet::mobile {

void TrackingLaw::velocities(const Pose& pose, Point target, double& v, double& w) const {
  const double rho = distance(Point{pose.x, pose.y}, target);
  const double alpha = wrap_angle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.theta);
  // v = k_rho rho cos(alpha), w = k_alpha alpha: the robot turns towards the subgoal while closing in; a
  // large bearing error is turned away on the spot first, so the path stays near the straight leg.
  v = std::abs(alpha) > params.turn_first_rad ? 0.0
                                              : std::clamp(params.k_rho * rho * std::cos(alpha), 0.0, params.max_speed_mm_s);
  w = std::clamp(params.k_alpha * alpha, -params.max_turn_rad_s, params.max_turn_rad_s);
}

SimulatedRobot::SimulatedRobot(const OccupancyMap& true_floor, DriveParams drive, TrackingParams tracking,
                               PoseSensing sensing)
    : floor_(true_floor), onboard_(std::move(sensing)), drive_(drive), law_{tracking} {}

void SimulatedRobot::command(const Setpoint& setpoint) {
  if (setpoint.id == setpoint_.id && fresh_) return;  // a repeat of the one we follow
  setpoint_ = setpoint;
  fresh_ = true;
  state_ = setpoint.mode == MotionMode::HOLD ? MotionState::IDLE : MotionState::MOVING;
  best_progress_ = -1;
  if (setpoint.mode == MotionMode::HOLD) drive_.halt();
}

void SimulatedRobot::sense(const Pose& pose, double (&ranges)[infrared_count]) const {
  const double radius = law_.params.robot_radius_mm;
  for (int i = 0; i < infrared_count; ++i) {
    const double heading = pose.theta + infrared_angles[i];
    const Point edge{pose.x + radius * std::cos(heading), pose.y + radius * std::sin(heading)};
    ranges[i] = floor_.cast_ray(edge, heading, law_.params.infrared_range_mm);
  }
}

double SimulatedRobot::camera_clear(const Pose& pose) const {
  const double radius = law_.params.robot_radius_mm;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double clear = law_.params.camera_lookahead_mm;
  for (const double side : {-0.5, 0.0, 0.5}) {
    const Point from{pose.x + radius * c - side * radius * s, pose.y + radius * s + side * radius * c};
    clear = std::min(clear, floor_.cast_ray(from, pose.theta, law_.params.camera_lookahead_mm));
  }
  return clear;
}

Report SimulatedRobot::report(double now, const RobotState& robot) const {
  Report r;
  r.time = now;
  r.pose = OnBoardPose::believed(robot.estimate, robot.truth);
  if (robot.estimate.valid) {
    const PoseEstimator estimate(robot.estimate, onboard_.sensing().filter);
    r.position_sigma_mm = estimate.position_sigma_mm();
    r.heading_sigma_rad = estimate.heading_sigma_rad();
  }
  r.setpoint_id = setpoint_.id;
  r.state = state_;
  sense(robot.truth, r.infrared_mm);
  r.camera_clear_mm = camera_clear(robot.truth);
  return r;
}

void SimulatedRobot::control(double now, const Pose& pose, const Pose& truth) {
  const TrackingParams& p = law_.params;
  if (state_ != MotionState::MOVING) {
    drive_.halt();
    return;
  }
  double error = 0;  // what is left to do, in mm (of arc for a turn)
  double v = 0;
  double w = 0;
  if (setpoint_.mode == MotionMode::TRACK) {
    error = distance(Point{pose.x, pose.y}, setpoint_.target);
    if (error <= setpoint_.tolerance_mm) {
      state_ = MotionState::REACHED;
      drive_.halt();
      return;
    }
    law_.velocities(pose, setpoint_.target, v, w);
    double ranges[infrared_count];
    sense(truth, ranges);
    const double ahead = std::min({ranges[1], ranges[2], ranges[3]});
    // The paper's blockage comes from the visual sensor: the camera's view of the path, next to the infrared.
    if (v > 0 && std::min(ahead, camera_clear(truth)) < p.stop_distance_mm) {
      state_ = MotionState::BLOCKED;
      drive_.halt();
      return;
    }
    // Slow down near what the sensors see ahead, but never to a crawl that would hide a blockage.
    if (ahead < p.slow_distance_mm) {
      v *= std::max(0.3, (ahead - p.stop_distance_mm) / (p.slow_distance_mm - p.stop_distance_mm));
    }
  } else {
    if (best_progress_ < 0) turn_goal_ = wrap_angle(pose.theta + setpoint_.turn_rad);
    const double left = wrap_angle(turn_goal_ - pose.theta);
    error = std::abs(left) * p.robot_radius_mm;
    if (std::abs(left) < 0.03) {
      state_ = MotionState::REACHED;
      drive_.halt();
      return;
    }
    w = std::clamp(p.k_alpha * left, -p.max_turn_rad_s, p.max_turn_rad_s);
    if (std::abs(w) < 0.3) w = std::copysign(0.3, left);
  }
  if (best_progress_ < 0 || error < best_progress_ - p.progress_mm) {
    best_progress_ = error;
    progress_at_ = now;
  } else if (now - progress_at_ > p.progress_window_s) {
    state_ = MotionState::NO_PROGRESS;
    drive_.halt();
    return;
  }
  double left_speed = 0;
  double right_speed = 0;
  drive_.inverse_kinematics(v, w, left_speed, right_speed);
  // Scale both wheels together so a saturated wheel keeps the curvature.
  const double top = drive_.params().motor_gain_rad_s * 0.9;
  const double scale = std::max({1.0, std::abs(left_speed) / top, std::abs(right_speed) / top});
  drive_.set_targets(left_speed / scale, right_speed / scale);
}

void SimulatedRobot::advance(double dt, double now, RobotState& robot) {
  // The tracking loop runs at the wheel loop's rate; each period first decides, then drives.
  const double period = drive_.params().control_period_s;
  pending_s_ += dt;
  double t = now - pending_s_;
  // Rounding must not drop a period: slices that add up to whole periods give every one of them.
  while (pending_s_ >= period * (1 - 1e-9)) {
    pending_s_ -= period;
    t += period;
    control(t, OnBoardPose::believed(robot.estimate, robot.truth), robot.truth);
    const Pose before = robot.truth;
    drive_.advance(period, robot.truth);
    onboard_.update(before, robot.truth, period, t, robot.estimate);
  }
}

}  // namespace cellnet::mobile
