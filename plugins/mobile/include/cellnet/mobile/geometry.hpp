// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Floor geometry of the mobile robot: points and poses in mm and radians (x right, y down the floor map).

#include <cmath>
#include <numbers>

namespace cellnet::mobile {

/// A point on the floor, mm.
struct Point {
  double x = 0;
  double y = 0;
};

/// The robot's pose on the floor: position in mm, heading in radians from +x towards +y.
struct Pose {
  double x = 0;
  double y = 0;
  double theta = 0;
};

/// Distance between two points, mm.
inline double distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

/// An angle brought into (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

}  // namespace cellnet::mobile
