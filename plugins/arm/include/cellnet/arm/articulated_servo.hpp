// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Simulated drives of an articulated arm behind the arm's task axes (x, y, z, yaw; the tool pointing
/// down): each control period the task velocity set-point becomes joint set-points through the inverse
/// kinematics nearest the present joints, and every joint's drive follows with its own lag, rate limits
/// and end stops. The MotionController tracks paths on it unchanged (Fig. 15's loop around the joints).

#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "cellnet/arm/joint_space.hpp"
#include "cellnet/arm/kinematics.hpp"
#include "cellnet/arm/servo.hpp"

namespace cellnet::arm {

/// The task axes' pose of the tool (pointing down, turned by yaw) as a pose in the task frame.
Eigen::Isometry3d tool_pose(const AxisVector& axes);

/// The simulated articulated arm. Not thread-safe: the device's step thread owns it.
class ArticulatedServo final : public ServoBackend, public JointSpace {
 public:
  /// An arm standing at `base` (its base in the task frame) with the tool at `start`, on the inverse solution
  /// nearest the model's ready joints; nullptr with `error` set when `start` cannot be reached.
  static std::unique_ptr<ArticulatedServo> make(const ArmModel& model, const Eigen::Isometry3d& base,
                                                const AxisVector& start, SimServoParams params, std::string& error);

  /// The tool's task axes, from the joints by forward kinematics (yaw kept continuous).
  [[nodiscard]] AxisVector positions() const override { return position_; }
  /// The tool's task velocity over the last control period.
  [[nodiscard]] AxisVector velocities() const override { return velocity_; }
  /// Drives the joints for `dt` s towards the tool moving at `velocity` (task axes).
  void command(const AxisVector& velocity, double dt) override;
  /// 0 once a joint hit its end stop or the set-point left the reachable space, else -1.
  [[nodiscard]] int fault_axis() const override { return fault_.empty() ? -1 : 0; }
  /// Which joint hit its end stop, or why the set-point could not be reached.
  [[nodiscard]] std::string fault_text() const override { return fault_; }
  /// "" when the tool can be at `pose` from the present joints' branch; otherwise why not.
  [[nodiscard]] std::string check_pose(const AxisVector& pose) const override;
  /// Stops every joint at once.
  void halt() override { joint_velocity_ = {}; }
  /// Free motions interpolate in this arm's joints.
  [[nodiscard]] const JointSpace* joint_space() const override { return this; }
  /// The joints for the tool at `pose` on the present branch.
  [[nodiscard]] std::optional<JointVector> joints_at(const AxisVector& pose, std::string& error) const override;
  /// The tool's task axes at `q`.
  [[nodiscard]] AxisVector axes_at(const JointVector& q, double near_yaw) const override { return axes_of(q, near_yaw); }
  /// `q` with the wrist re-solved so that the tool points down.
  [[nodiscard]] std::optional<JointVector> with_tool_down(const JointVector& q, std::string& error) const override;
  /// The tool's pose at `q` as a position.
  [[nodiscard]] Eigen::Isometry3d pose_at(const JointVector& q) const override;
  /// "" when `q` is within the travel, on the present branch (the arm does not swing over to another) and
  /// has the tool pointing down (the task axes keep it so).
  [[nodiscard]] std::string check_joints(const JointVector& q) const override;
  /// The model's joints.
  [[nodiscard]] const std::array<DhJoint, joint_count>& joint_limits() const override {
    return kinematics_.model().joints;
  }
  /// The joint angles (degrees).
  [[nodiscard]] const JointVector& joints() const { return joints_; }
  /// The arm's kinematics.
  [[nodiscard]] const Kinematics& kinematics() const { return kinematics_; }

 private:
  ArticulatedServo(Kinematics kinematics, const Eigen::Isometry3d& base, const JointVector& start,
                   SimServoParams params);
  [[nodiscard]] Eigen::Isometry3d in_base(const AxisVector& axes) const;
  [[nodiscard]] AxisVector axes_of(const JointVector& q, double near_yaw) const;

  Kinematics kinematics_;
  Eigen::Isometry3d base_;
  SimServoParams params_;
  JointVector joints_;
  JointVector joint_velocity_{};
  AxisVector position_{};
  AxisVector velocity_{};
  std::string fault_;
};

}  // namespace cellnet::arm
