// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Runs a sequence program on the arm: motions through the MotionController, hand statements
/// through a HandDriver, FRAME, SPEED, DELAY, CONTINUE and STOP on the runner's own state.

#include <optional>
#include <string>

#include "cellnet/arm/motion_controller.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/program.hpp"

namespace cellnet::arm {

/// The hand as a program drives it (the arm device backs it with the simulated hand in the world).
class HandDriver {
 public:
  virtual ~HandDriver() = default;
  /// Starts opening; returns the refusal ("" when started).
  virtual std::string open() = 0;
  /// Starts closing lightly.
  virtual void close() = 0;
  /// Starts a grasp with at most `max_force_n`.
  virtual void grasp(double max_force_n) = 0;
  /// Arms release on contact; returns the refusal.
  virtual std::string arm_release() = 0;
  /// True when the hand's activity has ended.
  [[nodiscard]] virtual bool settled() const = 0;
  /// Why the last activity failed ("" when it did not).
  [[nodiscard]] virtual std::string failure() const = 0;
  /// True while a part is held.
  [[nodiscard]] virtual bool holding() const = 0;
  /// The proximity arrays' estimate of the object between the fingers: offset across (mm) and edge
  /// angle (degrees) to the fingers' planes; nullopt when they do not see one.
  [[nodiscard]] virtual std::optional<std::pair<double, double>> proximity() const = 0;
};

/// The pose of a position as the arm's axes (x, y, z, yaw), with the yaw taken nearest to `near_yaw`.
AxisVector to_axes(const Eigen::Isometry3d& pose, double near_yaw);

/// What the program is doing.
enum class RunState { RUNNING, DONE, FAILED };

/// One program run. Not thread-safe: the device's step thread owns it.
class ProgramRunner {
 public:
  /// `positions` holds the taught and on-line positions; `default_force_n` is GRASP's without a number.
  ProgramRunner(robot::Program program, robot::PositionTable positions, MotionController& motion, HandDriver& hand,
                double default_force_n);

  /// MOVE to a precision point keeps the tool pointing down: its joints 1-3 are taken, the wrist re-solved
  /// (the arm device's `wrist: down` command param, which teach-in's joint jogs send).
  void keep_tool_down() { keep_tool_down_ = true; }
  /// Advances by `dt` seconds (one control period is the natural step).
  void step(double dt);
  /// What the run is doing.
  [[nodiscard]] RunState state() const { return state_; }
  /// `FILE:LINE: STATEMENT: why` when the run failed.
  [[nodiscard]] const std::string& failure() const { return failure_; }
  /// Fails the run from outside (the part slipped, the device was stopped).
  void abort(const std::string& why);
  /// The statement running now (its index), or the count when done.
  [[nodiscard]] std::size_t current() const { return index_; }
  /// Statements in the program.
  [[nodiscard]] std::size_t statement_count() const { return program_.statements.size(); }

 private:
  bool begin(const robot::Statement& s);
  bool poll(const robot::Statement& s, double dt);
  bool start_motion(const Segment& segment);
  /// MOVE, APPRO, DEPART: joint-interpolated on an articulated arm, each axis on its own law on a Cartesian one.
  bool start_free_motion(const AxisVector& target);
  bool start_joint_motion(const JointVector& to);
  /// The joints of a precision point MOVE names on an articulated arm; nullptr otherwise, or when refused
  /// (then the run has failed).
  const JointVector* precision_point(const robot::Term& term);
  bool tool_down(const JointSpace& space, const std::string& name);
  bool resolve(const robot::Term& term, AxisVector& out);
  bool next_is_motion() const;
  void fail(const std::string& why);

  robot::Program program_;
  robot::PositionTable positions_;
  MotionController& motion_;
  HandDriver& hand_;
  double default_force_n_;
  RunState state_ = RunState::RUNNING;
  std::string failure_;
  std::size_t index_ = 0;
  bool active_ = false;
  int phase_ = 0;
  double timer_ = 0;
  double speed_ = 1.0;
  bool continue_ = false;
  AxisVector reference_{};
  JointVector precision_target_{};
  bool keep_tool_down_ = false;  // where the last motion was told to end: the next one starts there
};

}  // namespace cellnet::arm
