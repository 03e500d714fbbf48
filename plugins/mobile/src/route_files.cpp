// SPDX-License-Identifier: Apache-2.0
// Route programs and position data of the mobile robot.
#include "cellnet/mobile/route_files.hpp"

#include <fstream>
#include <numbers>
#include <sstream>

#include "cellnet/mobile/text_lines.hpp"

namespace cellnet::mobile {
namespace {

bool read_lines(const std::string& path, std::string& error, const auto& each) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  return for_each_line(in, path, error, each);
}

}  // namespace

bool read_route_program(const std::string& path, RouteProgram& out, std::string& error) {
  out = {};
  const bool ok = read_lines(path, error, [&](const std::string& key, std::istringstream& fields) -> std::string {
    std::string value;
    fields >> value;
    if (key == "GOAL") {
      if (value.empty()) return "GOAL needs a position name";
      out.goal = value;
    } else if (key == "SUBGOALS") {
      if (value != "auto") return "SUBGOALS must be `auto` (the planner computes them), not '" + value + "'";
    } else if (key != "STOP") {
      return "unknown statement '" + key + "' (expected GOAL, SUBGOALS or STOP)";
    }
    return {};
  });
  if (ok && out.goal.empty()) {
    error = path + ": the program names no GOAL";
    return false;
  }
  return ok;
}

bool read_positions(const std::string& path, std::map<std::string, Pose>& out, std::string& error) {
  return read_lines(path, error, [&](const std::string& name, std::istringstream& fields) -> std::string {
    double x = 0;
    double y = 0;
    double z = 0;
    double roll = 0;
    double pitch = 0;
    double yaw = 0;
    if (!(fields >> x >> y >> z >> roll >> pitch >> yaw)) return "expected: name x y z roll pitch yaw";
    out[name] = Pose{x, y, yaw * std::numbers::pi / 180};
    return {};
  });
}

}  // namespace cellnet::mobile
