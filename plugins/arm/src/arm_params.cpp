#include "cellnet/arm/arm_params.hpp"

#include <cstdlib>
#include <sstream>
#include <vector>

#include "cellnet/robot_language/position_data.hpp"

namespace cellnet::arm {

namespace {

bool numbers(const plugin::Params& params, const std::string& key, std::size_t count, std::vector<double>& out,
             std::string& error) {
  const auto it = params.find(key);
  if (it == params.end()) return true;
  std::istringstream in(it->second);
  std::vector<double> values;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (*end != '\0' || !(v == v) || std::abs(v) > 1e7) {
      values.clear();
      break;
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    error = "`" + key + "` must be " + std::to_string(count) + " number" + (count == 1 ? "" : "s") +
            " separated by spaces, not '" + it->second + "'";
    return false;
  }
  out = values;
  return true;
}

bool number(const plugin::Params& params, const std::string& key, double low, double high, double& out,
            std::string& error) {
  std::vector<double> v;
  if (!numbers(params, key, 1, v, error)) return false;
  if (v.empty()) return true;
  if (v[0] < low || v[0] > high) {
    error = "`" + key + "` must be from " + std::to_string(low) + " to " + std::to_string(high);
    return false;
  }
  out = v[0];
  return true;
}

bool pose(const plugin::Params& params, const std::string& key, Eigen::Isometry3d& out, std::string& error) {
  std::vector<double> v;
  if (!numbers(params, key, 6, v, error)) return false;
  if (!v.empty()) out = robot::pose(v[0], v[1], v[2], v[3], v[4], v[5]);
  return true;
}

}  // namespace

bool read_arm_params(const plugin::Params& params, ArmParams& out, std::string& error) {
  // Defaults match nets/programs/station.pos and the mobile robot's station pose in mobile.pos.
  out.sim_table = robot::pose(250, -200, 0, 0, 0, 0);
  out.sim_floor = robot::pose(-650, 2730, 0, 0, 0, -90);
  for (std::size_t i = 0; i < axis_count; ++i) {
    std::vector<double> v;
    const std::string key = std::string("axis.") + axis_names[i];
    if (!numbers(params, key, 4, v, error)) return false;
    if (v.empty()) continue;
    if (!(v[0] < v[1]) || v[2] <= 0 || v[3] <= 0) {
      error = "`" + key + "` is min max max_velocity max_acceleration, with min < max and positive rates";
      return false;
    }
    out.limits.axes[i] = AxisLimits{v[0], v[1], v[2], v[3]};
  }
  std::vector<double> home;
  if (!numbers(params, "home", 4, home, error)) return false;
  if (!home.empty()) out.home = {home[0], home[1], home[2], home[3]};
  std::vector<double> tray;
  if (!numbers(params, "sim.tray", 3, tray, error)) return false;
  if (!tray.empty()) out.sim_tray = {tray[0], tray[1], tray[2]};
  if (const auto it = params.find("part_pose"); it != params.end()) {
    if (it->second == "variable") {
      out.part_source = PartSource::VARIABLE;
    } else if (it->second == "world") {
      out.part_source = PartSource::WORLD;
    } else {
      error = "`part_pose` must be 'variable' (the vision result) or 'world' (simulated vision), not '" + it->second + "'";
      return false;
    }
  }
  if (const auto it = params.find("part_variable"); it != params.end()) out.part_variable = it->second;
  return pose(params, "sim.table", out.sim_table, error) && pose(params, "sim.floor", out.sim_floor, error) &&
         number(params, "grasp_force", 0.1, 500, out.default_force_n, error) &&
         number(params, "tolerance_mm", 1e-6, 50, out.motion.tolerance_mm, error) &&
         number(params, "tolerance_deg", 1e-6, 45, out.motion.tolerance_deg, error) &&
         number(params, "blend_mm", 0, 100, out.motion.blend_mm, error) &&
         number(params, "time_factor", 1, 100, out.motion.time_factor, error) &&
         number(params, "sim.stiction", 0, 1000, out.servo.stiction, error) &&
         number(params, "sim.lag_s", 1e-4, 1, out.servo.lag_s, error);
}

}  // namespace cellnet::arm
