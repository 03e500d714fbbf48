// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the vision device's log says it found: the part_pose of each IDENTIFY, and the angle distance the
// tests compare poses with.

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace cellnet::test {

/// A part_pose as the vision device logs it: [x_mm, y_mm, angle_deg, part_id].
struct LoggedPose {
  double x_mm = 0, y_mm = 0, angle_deg = 0, id = 0;
};

/// Every part_pose the vision device logged, in order.
inline std::vector<LoggedPose> logged_poses(const std::string& log) {
  static const std::regex pattern(R"(part_pose (-?[0-9.]+) (-?[0-9.]+) ([0-9.]+) ([0-9]+))");
  std::vector<LoggedPose> out;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), pattern); it != std::sregex_iterator(); ++it) {
    out.push_back(LoggedPose{std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])});
  }
  return out;
}

/// The difference of two part angles, which repeat every 180 degrees.
inline double angle_error(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

}  // namespace cellnet::test
