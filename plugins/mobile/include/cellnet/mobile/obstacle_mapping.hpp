// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The trajectory controller's local map update: what the infrared sensors report goes into the map
/// it plans on.

#include "cellnet/mobile/occupancy_map.hpp"
#include "cellnet/mobile/robot_link.hpp"
#include "cellnet/mobile/simulated_robot.hpp"

namespace cellnet::mobile {

/// Marks, for every sensor that sees something, a short stretch of the obstacle's face across its ray
/// (a point alone would let the planner squeeze past an unseen part of the face). Returns the cells newly
/// marked.
int map_seen_obstacles(OccupancyMap& known, const Report& report, const TrackingParams& robot = {});

}  // namespace cellnet::mobile
