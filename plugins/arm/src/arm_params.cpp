// SPDX-License-Identifier: Apache-2.0
#include "cellnet/arm/arm_params.hpp"

#include <vector>

#include "cellnet/robot_language/position_data.hpp"

namespace cellnet::arm {

namespace {

using plugin::ParamSpec;
using plugin::ParamType;

/// A coordinate this large is a typo, not a position in a work cell.
constexpr double FAR_MM = 1e7;

/// A list of `count` coordinates.
constexpr ParamSpec coordinates(const char* name, std::uint32_t count, const char* default_value, const char* help) {
  return ParamSpec{.name = name, .type = ParamType::NUMBERS, .default_value = default_value, .help = help,
                   .min = -FAR_MM, .max = FAR_MM, .count = count};
}

static_assert(axis_count == 4, "one axis.NAME entry per axis below");
// Defaults match nets/programs/station.pos and the mobile robot's station pose in mobile.pos.
constexpr ParamSpec ARM_PARAMS[] = {
    coordinates("axis.x", 4, nullptr, "min max max_velocity max_acceleration of axis x (default: the arm's own)"),
    coordinates("axis.y", 4, nullptr, "min max max_velocity max_acceleration of axis y"),
    coordinates("axis.z", 4, nullptr, "min max max_velocity max_acceleration of axis z"),
    coordinates("axis.yaw", 4, nullptr, "min max max_velocity max_acceleration of axis yaw"),
    coordinates("home", 4, "250 0 300 0", "x y z yaw where the simulated arm starts"),
    {.name = "model", .type = ParamType::CHOICE, .default_value = "cartesian",
     .help = "the arm: Cartesian x y z and a wrist yaw, or a six-axis articulated preset on simulated joints",
     .choices = "cartesian|puma560|kr6_r900"},
    coordinates("kinematics.base", 6, nullptr,
                "x y z roll pitch yaw of the articulated arm's base in the task frame (default: the preset's)"),
    {.name = "kinematics.tool_mm", .type = ParamType::NUMBER, .default_value = nullptr,
     .help = "flange to tool point along the last joint's axis (default: the preset's)", .min = 0, .max = 1000},
    coordinates("sim.tray", 3, "0 0 60", "the tray's centre on the mobile robot (its frame; z above the floor)"),
    coordinates("sim.table", 6, "250 -200 0 0 0 0", "the station table's frame in the arm's base frame"),
    coordinates("sim.floor", 6, "-650 2730 0 0 0 -90", "the floor's frame in the arm's base frame"),
    {.name = "part_pose", .type = ParamType::CHOICE, .default_value = "variable",
     .help = "where `part` comes from: the vision result (variable) or simulated vision (world)",
     .choices = "variable|world"},
    {.name = "part_variable", .type = ParamType::STRING, .default_value = "part_pose",
     .help = "the shared variable the vision device writes"},
    {.name = "grasp_force", .type = ParamType::NUMBER, .default_value = "20", .help = "N, GRASP's without a number",
     .min = 0.1, .max = 500},
    {.name = "tolerance_mm", .type = ParamType::NUMBER, .default_value = "0.5",
     .help = "a stopping motion ends when the tool is this close", .min = 1e-6, .max = 50},
    {.name = "tolerance_deg", .type = ParamType::NUMBER, .default_value = "0.5", .help = "... and the wrist this close",
     .min = 1e-6, .max = 45},
    {.name = "blend_mm", .type = ParamType::NUMBER, .default_value = "5",
     .help = "a continuing motion hands over this close to its end", .min = 0, .max = 100},
    {.name = "time_factor", .type = ParamType::NUMBER, .default_value = "2",
     .help = "a motion may take this many times its planned duration", .min = 1, .max = 100},
    {.name = "sim.stiction", .type = ParamType::NUMBER, .default_value = "0",
     .help = "velocity commands below this (mm/s, deg/s) do not move an axis", .min = 0, .max = 1000},
    {.name = "sim.lag_s", .type = ParamType::NUMBER, .default_value = "0.02",
     .help = "first-order lag of each drive's velocity loop", .min = 1e-4, .max = 1},
};

Eigen::Isometry3d pose(const std::vector<double>& v) { return robot::pose(v[0], v[1], v[2], v[3], v[4], v[5]); }

}  // namespace

std::span<const plugin::ParamSpec> arm_parameters() { return ARM_PARAMS; }

bool read_arm_params(const plugin::ParamValues& values, ArmParams& out, std::string& error) {
  for (std::size_t i = 0; i < axis_count; ++i) {
    const std::string key = std::string("axis.") + axis_names[i];
    if (!values.has(key)) continue;
    const auto& v = values.numbers(key);
    if (!(v[0] < v[1]) || v[2] <= 0 || v[3] <= 0) {
      error = "`" + key + "` is min max max_velocity max_acceleration, with min < max and positive rates";
      return false;
    }
    out.limits.axes[i] = AxisLimits{v[0], v[1], v[2], v[3]};
  }
  const auto& home = values.numbers("home");
  out.home = {home[0], home[1], home[2], home[3]};
  if (const auto& model = values.text("model"); model != "cartesian") {
    out.articulated = arm_model(model);
    if (values.has("kinematics.base")) out.articulated->base = pose(values.numbers("kinematics.base"));
    if (values.has("kinematics.tool_mm")) out.articulated->tool_mm = values.number("kinematics.tool_mm");
  } else if (values.has("kinematics.base") || values.has("kinematics.tool_mm")) {
    error = "`kinematics.*` is for an articulated arm: set `model` to one of " + std::string(arm_model_names());
    return false;
  }
  const auto& tray = values.numbers("sim.tray");
  out.sim_tray = {tray[0], tray[1], tray[2]};
  out.sim_table = pose(values.numbers("sim.table"));
  out.sim_floor = pose(values.numbers("sim.floor"));
  out.part_source = values.text("part_pose") == "world" ? PartSource::WORLD : PartSource::VARIABLE;
  out.part_variable = values.text("part_variable");
  out.default_force_n = values.number("grasp_force");
  out.motion.tolerance_mm = values.number("tolerance_mm");
  out.motion.tolerance_deg = values.number("tolerance_deg");
  out.motion.blend_mm = values.number("blend_mm");
  out.motion.time_factor = values.number("time_factor");
  out.servo.stiction = values.number("sim.stiction");
  out.servo.lag_s = values.number("sim.lag_s");
  return true;
}

}  // namespace cellnet::arm
