// SPDX-License-Identifier: Apache-2.0
// Infrared hits into the trajectory controller's map.
#include "cellnet/mobile/obstacle_mapping.hpp"

#include <cmath>

namespace cellnet::mobile {

namespace {
constexpr double FACE_HALF_WIDTH_MM = 150;
}  // namespace

int map_seen_obstacles(OccupancyMap& known, const Report& report, const TrackingParams& robot) {
  int marked = 0;
  for (int i = 0; i < infrared_count; ++i) {
    if (report.infrared_mm[i] >= robot.infrared_range_mm) continue;
    const double heading = report.pose.theta + infrared_angles[i];
    // Half a cell beyond the measured edge, so the mark lands inside the obstacle.
    const double reach = robot.robot_radius_mm + report.infrared_mm[i] + known.cell_mm() / 2;
    const Point hit{report.pose.x + reach * std::cos(heading), report.pose.y + reach * std::sin(heading)};
    for (double across = -FACE_HALF_WIDTH_MM; across <= FACE_HALF_WIDTH_MM; across += known.cell_mm() / 2) {
      const Point p{hit.x - across * std::sin(heading), hit.y + across * std::cos(heading)};
      if (!known.occupied(p)) {
        known.mark(p);
        ++marked;
      }
    }
  }
  return marked;
}

}  // namespace cellnet::mobile
