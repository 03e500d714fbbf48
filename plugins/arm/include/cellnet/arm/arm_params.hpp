// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The arm device's parameters (plugins/README.md, "arm"), read and checked in one place.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>

#include "cellnet/arm/kinematics.hpp"
#include "cellnet/arm/motion_controller.hpp"
#include "cellnet/arm/servo.hpp"
#include "cellnet/plugin/device.hpp"

namespace cellnet::arm {

/// Where the arm gets the on-line position `part` from.
enum class PartSource {
  VARIABLE,  ///< the shared variable part_pose that the vision device writes (C2)
  WORLD,     ///< simulation only: the first part at the station, as a perfect camera would see it
};

/// Everything the arm device reads from its configuration.
struct ArmParams {
  ArmLimits limits;
  MotionSettings motion;
  SimServoParams servo;
  AxisVector home{250, 0, 300, 0};        ///< where the simulated arm starts
  /// The articulated arm (its preset, with kinematics.base and kinematics.tool_mm applied); none: Cartesian.
  std::optional<ArmModel> articulated;
  PartSource part_source = PartSource::VARIABLE;
  std::string part_variable = "part_pose";
  double default_force_n = 20;
  /// Simulation layout: the station table's frame and the floor's frame in the arm's base frame, and the
  /// tray's centre on the mobile robot (its own frame; z is the tray's height above the floor).
  Eigen::Isometry3d sim_table = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d sim_floor = Eigen::Isometry3d::Identity();
  Eigen::Vector3d sim_tray{0, 0, 60};
  double tray_half_size_mm = 70;
};

/// The declarations of the arm's own parameters (the arm device adds the hand's and the slip fault's).
std::span<const plugin::ParamSpec> arm_parameters();

/// Reads values read against arm_parameters() into `out`; false with `error` naming the key and what is wrong
/// (what the types alone do not say, e.g. an axis whose min is not below its max).
bool read_arm_params(const plugin::ParamValues& values, ArmParams& out, std::string& error);

}  // namespace cellnet::arm
