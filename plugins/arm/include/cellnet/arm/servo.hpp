// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The arm's axes: x, y, z of a Cartesian arm and the wrist's yaw, their limits, and the seam where
/// a real servo amplifier plugs in (ServoBackend), with the simulated one (SimServo).

#include <array>
#include <cstddef>
#include <string>

namespace cellnet::arm {

class JointSpace;

/// Axes of the arm: x, y, z (mm) and the wrist's yaw (degrees).
inline constexpr std::size_t axis_count = 4;
/// One value per axis.
using AxisVector = std::array<double, axis_count>;
/// The axes' names, for messages.
inline constexpr std::array<const char*, axis_count> axis_names = {"x", "y", "z", "yaw"};

/// Travel, velocity and acceleration limits of one axis (mm or degrees, per s, per s^2).
struct AxisLimits {
  double min = 0;
  double max = 0;
  double max_velocity = 0;
  double max_acceleration = 0;
};

/// The arm's limits: a 800 x 1000 x 500 mm Cartesian work space and a +-270 degree wrist by default.
struct ArmLimits {
  std::array<AxisLimits, axis_count> axes = {AxisLimits{0, 800, 500, 2000}, AxisLimits{-400, 600, 500, 2000},
                                             AxisLimits{-50, 450, 300, 1500}, AxisLimits{-270, 270, 360, 1440}};
};

/// The seam for a real arm: servo drives that take velocity set-points at the control rate.
/// @note called from the device's step thread only; must not block.
class ServoBackend {
 public:
  virtual ~ServoBackend() = default;
  /// Measured axis positions.
  [[nodiscard]] virtual AxisVector positions() const = 0;
  /// Measured axis velocities.
  [[nodiscard]] virtual AxisVector velocities() const = 0;
  /// Sends velocity set-points for the next `dt` seconds.
  virtual void command(const AxisVector& velocity, double dt) = 0;
  /// The axis that ran into an end stop (or whose drive faulted), or -1.
  [[nodiscard]] virtual int fault_axis() const = 0;
  /// What faulted, for the command's reason (only when fault_axis() >= 0).
  [[nodiscard]] virtual std::string fault_text() const {
    return std::string("axis ") + axis_names[static_cast<std::size_t>(fault_axis())] + " hit its end stop";
  }
  /// "" when the drives can take the tool to `pose`; otherwise why not (an articulated arm: out of reach,
  /// singular, beyond a joint's travel). The Cartesian axes' travel is the MotionController's own check.
  [[nodiscard]] virtual std::string check_pose(const AxisVector& /*pose*/) const { return {}; }
  /// Stops every axis at once (emergency stop).
  virtual void halt() = 0;
  /// The arm's joints when free motions interpolate in them (an articulated arm); nullptr otherwise.
  [[nodiscard]] virtual const JointSpace* joint_space() const { return nullptr; }
};

/// Physics of the simulated drives.
struct SimServoParams {
  double lag_s = 0.02;         ///< first-order lag of each drive's velocity loop
  double stiction = 0;         ///< velocity commands below this (mm/s, deg/s) do not move an axis
};

/// One simulated drive's velocity after `dt` s of a velocity loop asked for `wanted`: a first-order lag,
/// limited in velocity and acceleration, deaf below the stiction (SimServo's axes, ArticulatedServo's joints).
double drive_velocity(double wanted, double velocity, const AxisLimits& limits, const SimServoParams& params,
                      double dt);

/// Simulated drives: a velocity loop with lag, acceleration and velocity limits, and hard end stops.
class SimServo final : public ServoBackend {
 public:
  SimServo(ArmLimits limits, AxisVector start, SimServoParams params = {});
  /// Simulated axis positions.
  [[nodiscard]] AxisVector positions() const override { return position_; }
  /// Simulated axis velocities.
  [[nodiscard]] AxisVector velocities() const override { return velocity_; }
  /// Integrates the drives for `dt` s towards `velocity`.
  void command(const AxisVector& velocity, double dt) override;
  /// The axis that hit its end stop, or -1.
  [[nodiscard]] int fault_axis() const override { return fault_axis_; }
  /// Stops every drive at once.
  void halt() override { velocity_ = {}; }
  /// Clears an end-stop fault (the operator backed the axis off).
  void reset_fault() { fault_axis_ = -1; }

 private:
  ArmLimits limits_;
  SimServoParams params_;
  AxisVector position_;
  AxisVector velocity_{};
  int fault_axis_ = -1;
};

}  // namespace cellnet::arm
