// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The joint space of an articulated arm as a joint-interpolated motion plans in it: the seam between
/// the trajectory (which knows time laws) and the arm's servo (which knows its kinematics and branch).

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "cellnet/arm/kinematics.hpp"
#include "cellnet/arm/servo.hpp"

namespace cellnet::arm {

/// An arm's joints seen from the task axes. Not thread-safe: owned by the device's step thread with its servo.
class JointSpace {
 public:
  virtual ~JointSpace() = default;
  /// The joints that put the tool at `pose` on the branch of the present joints; nullopt with `error` set.
  [[nodiscard]] virtual std::optional<JointVector> joints_at(const AxisVector& pose, std::string& error) const = 0;
  /// The tool's task axes at joints `q`, the yaw taken nearest to `near_yaw`.
  [[nodiscard]] virtual AxisVector axes_at(const JointVector& q, double near_yaw) const = 0;
  /// The tool's pose at joints `q` as a position (its z axis up, opposite the tool's own).
  [[nodiscard]] virtual Eigen::Isometry3d pose_at(const JointVector& q) const = 0;
  /// `q` with joints 1-3 kept and the wrist turned so that the tool points down below the wrist centre, at the
  /// yaw `q` gives it (a teach-in joint jog on an arm whose task axes keep the tool vertical); nullopt with
  /// `error` set when the wrist cannot.
  [[nodiscard]] virtual std::optional<JointVector> with_tool_down(const JointVector& q, std::string& error) const = 0;
  /// "" when the arm can follow a motion to `q` (within the travel, on the present branch); otherwise why not.
  [[nodiscard]] virtual std::string check_joints(const JointVector& q) const = 0;
  /// Each joint's travel and its drive's velocity and acceleration limits.
  [[nodiscard]] virtual const std::array<DhJoint, joint_count>& joint_limits() const = 0;
};

}  // namespace cellnet::arm
