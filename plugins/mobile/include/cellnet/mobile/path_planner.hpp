// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The trajectory controller's global path planner (paper section 4.3): A* over the occupancy grid,
/// then the path pulled taut into a few straight legs whose corners are the subgoals.

#include <vector>

#include "cellnet/mobile/geometry.hpp"
#include "cellnet/mobile/occupancy_map.hpp"

namespace cellnet::mobile {

/// How close the robot's centre may come to an obstacle.
struct PlannerClearance {
  double hard_mm = 260;  ///< never closer (the robot's radius, and the grid's rounding of up to a cell)
  double soft_mm = 450;  ///< preferred distance of the searched path; the legs between subgoals may cut it
};

/// Plans on a map of what the robot knows (the map it was given plus obstacles its sensors found).
class PathPlanner {
 public:
  PathPlanner(const OccupancyMap& known, PlannerClearance clearance);

  /// The subgoals from `start` to `goal` (the last one is `goal`); empty when no way exists.
  [[nodiscard]] std::vector<Point> plan(Point start, Point goal) const;
  /// True when the straight leg from a to b keeps the hard clearance (after leaving it, when a lies inside).
  [[nodiscard]] bool leg_clear(Point a, Point b) const;

 private:
  OccupancyMap hard_;
  OccupancyMap soft_;
};

}  // namespace cellnet::mobile
