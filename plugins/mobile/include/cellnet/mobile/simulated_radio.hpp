// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The simulation backend of RobotLink: a radio with latency and loss (and scripted drop-outs) in
/// front of a SimulatedRobot whose state (true pose, estimate) lives wherever `PoseAccess` keeps it (the
/// shared world).

#include <deque>
#include <functional>
#include <random>
#include <vector>

#include "cellnet/mobile/robot_link.hpp"
#include "cellnet/mobile/simulated_robot.hpp"

namespace cellnet::mobile {

/// The radio's behaviour.
struct RadioParams {
  double latency_s = 0.02;        ///< one-way delay of every message
  double loss = 0.0;              ///< probability that a message is lost, each way
  double report_period_s = 0.05;  ///< how often the robot reports
  std::uint32_t seed = 1;
  double dropout_start_s = -1;    ///< a scripted drop-out: no message passes from this time ...
  double dropout_s = 0;           ///< ... for this long (cell clock)
};

/// Runs `change` on the robot's state (under whatever lock guards it).
using PoseAccess = std::function<void(const std::function<void(RobotState&)>& change)>;

/// A simulated radio link to a simulated robot.
class SimulatedRadioLink final : public RobotLink {
 public:
  SimulatedRadioLink(RadioParams radio, SimulatedRobot robot, PoseAccess pose);

  void send(const Setpoint& setpoint, double now) override;
  void advance(double now) override;
  std::optional<Report> receive(double now) override;

  /// The robot on the far side (tests and fault injection).
  [[nodiscard]] SimulatedRobot& robot() { return robot_; }

 private:
  template <typename T>
  struct InFlight {
    double arrives;
    T message;
  };
  [[nodiscard]] bool passes(double now);

  RadioParams radio_;
  SimulatedRobot robot_;
  PoseAccess pose_;
  std::mt19937 random_;
  std::deque<InFlight<Setpoint>> up_;
  std::deque<InFlight<Report>> down_;
  double robot_time_ = -1;
  double next_report_ = 0;
};

}  // namespace cellnet::mobile
