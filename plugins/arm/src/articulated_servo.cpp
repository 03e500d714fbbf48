// SPDX-License-Identifier: Apache-2.0
#include "cellnet/arm/articulated_servo.hpp"

#include <algorithm>
#include <cmath>

namespace cellnet::arm {

namespace {
constexpr double DEG = M_PI / 180;
}

Eigen::Isometry3d tool_pose(const AxisVector& axes) {
  // The positions' z axis points up and the tool approaches along it from above (station.pos): the tool's
  // own z axis, the last joint's, points down.
  return Eigen::Translation3d(axes[0], axes[1], axes[2]) * Eigen::AngleAxisd(axes[3] * DEG, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
}

std::unique_ptr<ArticulatedServo> ArticulatedServo::make(const ArmModel& model, const Eigen::Isometry3d& base,
                                                         const AxisVector& start, SimServoParams params,
                                                         std::string& error) {
  Kinematics kinematics(model);
  std::string why;
  const auto q = kinematics.nearest(base.inverse() * tool_pose(start), model.ready, why);
  if (!q) {
    error = "the arm's home cannot be reached by " + model.name + ": " + why;
    return nullptr;
  }
  return std::unique_ptr<ArticulatedServo>(new ArticulatedServo(std::move(kinematics), base, *q, params));
}

ArticulatedServo::ArticulatedServo(Kinematics kinematics, const Eigen::Isometry3d& base, const JointVector& start,
                                   SimServoParams params)
    : kinematics_(std::move(kinematics)), base_(base), params_(params), joints_(start) {
  position_ = axes_of(joints_, 0);
}

Eigen::Isometry3d ArticulatedServo::in_base(const AxisVector& axes) const { return base_.inverse() * tool_pose(axes); }

Eigen::Isometry3d ArticulatedServo::pose_at(const JointVector& q) const {
  return base_ * kinematics_.forward(q) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
}

AxisVector ArticulatedServo::axes_of(const JointVector& q, double near_yaw) const {
  const Eigen::Isometry3d tool = pose_at(q);
  const Eigen::Vector3d p = tool.translation();
  const double yaw = std::atan2(tool.linear()(1, 0), tool.linear()(0, 0)) / DEG;
  return {p.x(), p.y(), p.z(), near_yaw + std::remainder(yaw - near_yaw, 360.0)};
}

std::string ArticulatedServo::check_pose(const AxisVector& pose) const {
  std::string error;
  if (kinematics_.nearest(in_base(pose), joints_, error)) return {};
  return error;
}

std::optional<JointVector> ArticulatedServo::joints_at(const AxisVector& pose, std::string& error) const {
  return kinematics_.nearest(in_base(pose), joints_, error);
}

std::optional<JointVector> ArticulatedServo::with_tool_down(const JointVector& q, std::string& error) const {
  // Joints 1-3 put the wrist centre where it is (the wrist is spherical); the tool is to hang straight below it.
  const Eigen::Isometry3d at = pose_at(q);
  const double reach = kinematics_.model().joints[5].d_mm + kinematics_.model().tool_mm;
  const Eigen::Vector3d centre = at.translation() + reach * at.linear().col(2);  // a position's z is the tool's -z
  const Eigen::Vector3d tool = centre - reach * Eigen::Vector3d::UnitZ();
  const double yaw = axes_of(q, position_[3])[3];
  auto solved = kinematics_.nearest(in_base({tool.x(), tool.y(), tool.z(), yaw}), q, error);
  if (!solved) return solved;
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::abs((*solved)[i] - q[i]) > 1e-6) {
      error = "the wrist cannot keep the tool pointing down there";
      return std::nullopt;
    }
  }
  return solved;
}

std::string ArticulatedServo::check_joints(const JointVector& q) const {
  if (std::string why = kinematics_.check_limits(q); !why.empty()) return why;
  std::string error;
  const auto on_branch = kinematics_.nearest(kinematics_.forward(q), joints_, error);
  if (!on_branch) return error;
  const double tilt = std::acos(std::clamp(pose_at(q).linear()(2, 2), -1.0, 1.0)) / DEG;
  if (tilt > 0.01) {
    return "the tool does not point down there (tilted by " + std::to_string(tilt) +
           " degrees): this arm's task axes keep it vertical";
  }
  // The servo follows a set-point through the inverse nearest its joints: joints of another configuration
  // (elbow down for an arm elbow up) would be reached the other way round, so they are refused.
  for (std::size_t i = 0; i < joint_count; ++i) {
    if (std::abs(std::remainder((*on_branch)[i] - q[i], 360.0)) > 1e-6) {
      return "on another configuration (shoulder, elbow or wrist) than the arm's present one: joint " +
             std::to_string(i + 1) + " would be " + std::to_string((*on_branch)[i]) + " there";
    }
  }
  return {};
}

void ArticulatedServo::command(const AxisVector& velocity, double dt) {
  if (!fault_.empty()) return;
  AxisVector target = position_;
  for (std::size_t i = 0; i < axis_count; ++i) target[i] += velocity[i] * dt;
  std::string error;
  const auto wanted_joints = kinematics_.nearest(in_base(target), joints_, error);
  if (!wanted_joints) {
    joint_velocity_ = {};
    fault_ = "the set-point left the arm's working space: " + error;
    return;
  }
  for (std::size_t i = 0; i < joint_count; ++i) {
    const DhJoint& j = kinematics_.model().joints[i];
    const AxisLimits drive{j.min_deg, j.max_deg, j.max_velocity, j.max_acceleration};
    const double wanted = ((*wanted_joints)[i] - joints_[i]) / dt;
    joint_velocity_[i] = drive_velocity(wanted, joint_velocity_[i], drive, params_, dt);
    joints_[i] += joint_velocity_[i] * dt;
    if (joints_[i] < j.min_deg || joints_[i] > j.max_deg) {
      joints_[i] = std::clamp(joints_[i], j.min_deg, j.max_deg);
      joint_velocity_[i] = 0;
      fault_ = "joint " + std::to_string(i + 1) + " hit its end stop";
    }
  }
  const AxisVector before = position_;
  position_ = axes_of(joints_, before[3]);
  for (std::size_t i = 0; i < axis_count; ++i) velocity_[i] = (position_[i] - before[i]) / dt;
}

}  // namespace cellnet::arm
