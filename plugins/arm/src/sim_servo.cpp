// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>

#include "cellnet/arm/servo.hpp"

namespace cellnet::arm {

SimServo::SimServo(ArmLimits limits, AxisVector start, SimServoParams params)
    : limits_(limits), params_(params), position_(start) {}

double drive_velocity(double wanted, double velocity, const AxisLimits& limits, const SimServoParams& params,
                      double dt) {
  wanted = std::clamp(wanted, -limits.max_velocity, limits.max_velocity);
  if (std::abs(wanted) < params.stiction) wanted = 0;
  // The drive's velocity loop: a first-order lag, limited in acceleration.
  const double change = (wanted - velocity) * std::min(1.0, dt / params.lag_s);
  return velocity + std::clamp(change, -limits.max_acceleration * dt, limits.max_acceleration * dt);
}

void SimServo::command(const AxisVector& velocity, double dt) {
  for (std::size_t i = 0; i < axis_count; ++i) {
    const AxisLimits& l = limits_.axes[i];
    velocity_[i] = drive_velocity(velocity[i], velocity_[i], l, params_, dt);
    position_[i] += velocity_[i] * dt;
    if (position_[i] < l.min || position_[i] > l.max) {
      position_[i] = std::clamp(position_[i], l.min, l.max);
      velocity_[i] = 0;
      fault_axis_ = static_cast<int>(i);
    }
  }
}

}  // namespace cellnet::arm
