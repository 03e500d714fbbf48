// SPDX-License-Identifier: Apache-2.0
// The simulated radio: messages delayed, some lost, none during a drop-out; the robot stepped behind it.
#include "cellnet/mobile/simulated_radio.hpp"

namespace cellnet::mobile {

SimulatedRadioLink::SimulatedRadioLink(RadioParams radio, SimulatedRobot robot, PoseAccess pose)
    : radio_(radio), robot_(std::move(robot)), pose_(std::move(pose)), random_(radio.seed) {}

bool SimulatedRadioLink::passes(double now) {
  if (radio_.dropout_start_s >= 0 && now >= radio_.dropout_start_s && now < radio_.dropout_start_s + radio_.dropout_s) {
    return false;
  }
  return std::uniform_real_distribution<double>(0, 1)(random_) >= radio_.loss;
}

void SimulatedRadioLink::send(const Setpoint& setpoint, double now) {
  if (passes(now)) up_.push_back({now + radio_.latency_s, setpoint});
}

void SimulatedRadioLink::advance(double now) {
  if (robot_time_ < 0) robot_time_ = now;
  // The robot runs in slices up to each arrival, so a setpoint takes effect when it lands, not early.
  while (robot_time_ < now) {
    double until = std::min(now, next_report_);
    if (!up_.empty()) until = std::min(until, std::max(robot_time_, up_.front().arrives));
    const double dt = until - robot_time_;
    if (dt > 0) pose_([&](RobotState& robot) { robot_.advance(dt, until, robot); });
    robot_time_ = until;
    while (!up_.empty() && up_.front().arrives <= robot_time_) {
      robot_.command(up_.front().message);
      up_.pop_front();
    }
    if (robot_time_ >= next_report_) {
      next_report_ = robot_time_ + radio_.report_period_s;
      Report report;
      pose_([&](RobotState& robot) { report = robot_.report(robot_time_, robot); });
      if (passes(robot_time_)) down_.push_back({robot_time_ + radio_.latency_s, report});
    }
  }
}

std::optional<Report> SimulatedRadioLink::receive(double now) {
  if (down_.empty() || down_.front().arrives > now) return std::nullopt;
  Report report = down_.front().message;
  down_.pop_front();
  return report;
}

}  // namespace cellnet::mobile
