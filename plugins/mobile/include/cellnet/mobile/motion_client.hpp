// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The supervisor side of one motion over a RobotLink: the setpoint repeated until the robot echoes
/// it, the robot's reports read, and the link declared lost when reports stop coming (paper Fig. 19).

#include <optional>

#include "cellnet/mobile/robot_link.hpp"

namespace cellnet::mobile {

/// Where the motion stands, as the supervisor side knows it.
enum class MotionOutcome { IDLE, RUNNING, REACHED, BLOCKED, NO_PROGRESS, LINK_LOST };

/// Drives one robot through a link. @note One thread (the device's).
class MotionClient {
 public:
  MotionClient(RobotLink& link, double link_timeout_s, double resend_s = 0.1);

  /// Starts a motion (a new setpoint id); the previous one is replaced.
  void start(Setpoint setpoint, double now);
  /// Tells the robot to stand still and forgets the motion.
  void hold(double now);
  /// Advances the link, reads the reports that arrived, and says how the motion stands.
  MotionOutcome poll(double now);
  /// False when no report has arrived for the link time-out.
  [[nodiscard]] bool link_up(double now) const { return now - last_heard_ < link_timeout_s_; }
  /// The newest report, if any arrived.
  [[nodiscard]] const std::optional<Report>& last_report() const { return last_; }

 private:
  RobotLink& link_;
  double link_timeout_s_;
  double resend_s_;
  Setpoint setpoint_;
  bool active_ = false;
  double last_sent_ = -1e9;
  double last_heard_ = 0;
  bool heard_once_ = false;
  std::optional<Report> last_;
};

}  // namespace cellnet::mobile
