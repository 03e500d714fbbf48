// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The robot's on-board side in simulation: the target tracking controller (distance and angle to the
/// subgoal, tangent and angular velocity by state feedback) on the robot's estimate of its pose, inverse
/// kinematics to the wheel loop, the infrared range sensors and the camera on the true floor, and the checks
/// that stop it (blocked, no progress).

#include "cellnet/mobile/occupancy_map.hpp"
#include "cellnet/mobile/onboard_pose.hpp"
#include "cellnet/mobile/robot_link.hpp"
#include "cellnet/mobile/wheel_control.hpp"

namespace cellnet::mobile {

/// Gains and limits of the on-board controller.
struct TrackingParams {
  double k_rho = 1.2;             ///< tangent velocity per mm of distance, 1/s
  double k_alpha = 3.0;           ///< angular velocity per rad of bearing error, 1/s
  double max_speed_mm_s = 400;
  double max_turn_rad_s = 2.0;
  double turn_first_rad = 1.0;    ///< bearing error above which the robot turns on the spot first
  double robot_radius_mm = 200;
  double infrared_range_mm = 800;
  double stop_distance_mm = 120;  ///< an obstacle this close ahead (from the robot's edge) blocks the way
  double slow_distance_mm = 400;  ///< closer than this the robot slows down
  double progress_window_s = 2.0; ///< no progress for this long ends the motion
  double progress_mm = 15;        ///< ... progress meaning this much closer (or this much turned, in mm of arc)
  double camera_lookahead_mm = 1000;  ///< the camera sees a blocked path this far ahead of the robot's edge
};

/// The robot as the world keeps it: its true pose (physics) and its own estimate of it (its memory).
struct RobotState {
  Pose truth;
  EstimateMemory estimate;
};

/// State feedback of the target tracking controller: (v, w) from the distance rho and the bearing error alpha.
struct TrackingLaw {
  TrackingParams params;
  /// Tangent (mm/s) and angular (rad/s) velocity towards `target` from `pose`.
  void velocities(const Pose& pose, Point target, double& v, double& w) const;
};

/// The simulated robot: follows setpoints, senses, estimates its pose, reports. Its state is passed in (the
/// world holds it).
class SimulatedRobot {
 public:
  SimulatedRobot(const OccupancyMap& true_floor, DriveParams drive = {}, TrackingParams tracking = {},
                 PoseSensing sensing = {});

  /// Takes a setpoint (a newer id replaces the current motion).
  void command(const Setpoint& setpoint);
  /// Runs the on-board loops for dt seconds (fixed control periods), moving `robot.truth` and estimating it.
  void advance(double dt, double now, RobotState& robot);
  /// A report of the robot's state: its estimated pose and what its sensors see from the true one.
  [[nodiscard]] Report report(double now, const RobotState& robot) const;
  /// Infrared ranges at `pose` on the true floor, from the robot's edge.
  void sense(const Pose& pose, double (&ranges)[infrared_count]) const;
  /// How far ahead of the robot's edge the camera sees its path clear (a corridor half the robot's width),
  /// up to camera_lookahead_mm.
  [[nodiscard]] double camera_clear(const Pose& pose) const;

  [[nodiscard]] MotionState state() const { return state_; }
  [[nodiscard]] DifferentialDrive& drive() { return drive_; }
  [[nodiscard]] const TrackingParams& tracking() const { return law_.params; }

 private:
  /// One control period's decision: the law on the `believed` pose, the sensors on the `truth`.
  void control(double now, const Pose& believed, const Pose& truth);

  OccupancyMap floor_;
  OnBoardPose onboard_;
  DifferentialDrive drive_;
  TrackingLaw law_;
  Setpoint setpoint_;
  MotionState state_ = MotionState::IDLE;
  double turn_goal_ = 0;
  double best_progress_ = 0;  ///< the smallest remaining error (mm) so far
  double progress_at_ = 0;    ///< when it last shrank by progress_mm
  bool fresh_ = false;
  double pending_s_ = 0;
};

}  // namespace cellnet::mobile
