#include <algorithm>
#include <cmath>

#include "cellnet/arm/servo.hpp"

namespace cellnet::arm {

SimServo::SimServo(ArmLimits limits, AxisVector start, SimServoParams params)
    : limits_(limits), params_(params), position_(start) {}

void SimServo::command(const AxisVector& velocity, double dt) {
  for (std::size_t i = 0; i < axis_count; ++i) {
    const AxisLimits& l = limits_.axes[i];
    double wanted = std::clamp(velocity[i], -l.max_velocity, l.max_velocity);
    if (std::abs(wanted) < params_.stiction) wanted = 0;
    // The drive's velocity loop: a first-order lag, limited in acceleration.
    const double change = (wanted - velocity_[i]) * std::min(1.0, dt / params_.lag_s);
    velocity_[i] += std::clamp(change, -l.max_acceleration * dt, l.max_acceleration * dt);
    position_[i] += velocity_[i] * dt;
    if (position_[i] < l.min || position_[i] > l.max) {
      position_[i] = std::clamp(position_[i], l.min, l.max);
      velocity_[i] = 0;
      fault_axis_ = static_cast<int>(i);
    }
  }
}

}  // namespace cellnet::arm
