// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The mobile robot's sequence programs (`GOAL name`, `SUBGOALS auto`, `STOP name`) and its
/// position data (`name x y z roll pitch yaw`, mm and degrees), as in nets/programs/route_*.prg, mobile.pos.

#include <map>
#include <string>

#include "cellnet/mobile/geometry.hpp"

namespace cellnet::mobile {

/// A route program: where to go.
struct RouteProgram {
  std::string goal;  ///< a name of the position data
};

/// Reads a route program; false with `error` ("FILE:LINE: ...") when it is wrong.
bool read_route_program(const std::string& path, RouteProgram& out, std::string& error);
/// Reads position data into floor poses (x, y, yaw) by name; false with `error` when it is wrong.
bool read_positions(const std::string& path, std::map<std::string, Pose>& out, std::string& error);

}  // namespace cellnet::mobile
