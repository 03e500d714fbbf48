// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Position data: taught reference positions (`name x y z roll pitch yaw [in FRAME]`, mm and
/// degrees; or an articulated arm's joint angles, `name joints j1 ... j6`, VAL II's precision points) and
/// the positions a program computes from them, as Eigen transforms.

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/robot_language/problem.hpp"
#include "cellnet/robot_language/program.hpp"

namespace cellnet::robot {

/// A pose from x, y, z (mm) and roll, pitch, yaw (degrees, rotations about x, then y, then z of the
/// fixed frame: R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d pose(double x, double y, double z, double roll_deg, double pitch_deg, double yaw_deg);
/// The six numbers of `pose` (x, y, z, roll, pitch, yaw) for a transform.
std::vector<double> pose_numbers(const Eigen::Isometry3d& transform);

/// One taught position as written.
struct TaughtPosition {
  std::string name;
  Eigen::Isometry3d relative = Eigen::Isometry3d::Identity();  ///< relative to `frame`, or the base
  std::string frame;                                          ///< "" for the arm's base frame
  int line = 0;
  int column = 0;
};

/// One precision point as written: an articulated arm's joint angles (degrees), VAL II's `#name`.
struct JointPosition {
  std::string name;
  std::vector<double> angles_deg;
  int line = 0;
  int column = 0;
};

/// The tool's pose in the base frame at joint angles (degrees), or nullopt with `error` set: the arm's
/// forward kinematics, which the robot language does not know.
using JointsToPose = std::function<std::optional<Eigen::Isometry3d>(const std::vector<double>&, std::string&)>;

/// The positions a program may name: taught ones, on-line ones set by the device, frames defined on the way.
class PositionTable {
 public:
  /// Adds or replaces a position given in the base frame (an on-line position, or a FRAME's result).
  void set(const std::string& name, const Eigen::Isometry3d& in_base);
  /// Adds a taught position (resolved lazily, so it may name a frame defined later in the file).
  void teach(TaughtPosition position);
  /// Adds a precision point (joint angles); it resolves to a pose only through set_joints_to_pose().
  void teach_joints(JointPosition position);
  /// The precision point `name`, or nullptr when `name` is not one.
  [[nodiscard]] const JointPosition* joints(const std::string& name) const;
  /// How precision points become poses (an articulated arm's forward kinematics); unset, they are refused.
  void set_joints_to_pose(JointsToPose forward) { joints_to_pose_ = std::move(forward); }
  /// True when `name` is known (taught, on-line or defined).
  [[nodiscard]] bool has(const std::string& name) const;
  /// Every known name (for did-you-mean hints).
  [[nodiscard]] std::vector<std::string> names() const;
  /// The position in the base frame; nullopt with `error` set when unknown or its frames form a loop.
  std::optional<Eigen::Isometry3d> resolve(const std::string& name, std::string& error) const;
  /// A term (name, INV(name), TRANS(...)) in the base frame.
  std::optional<Eigen::Isometry3d> resolve(const Term& term, std::string& error) const;
  /// Evaluates a FRAME expression.
  std::optional<Eigen::Isometry3d> evaluate(const FrameExpr& expr, std::string& error) const;
  /// The taught entries (for writers and checks).
  [[nodiscard]] const std::map<std::string, TaughtPosition>& taught() const { return taught_; }

 private:
  std::optional<Eigen::Isometry3d> resolve_depth(const std::string& name, int depth, std::string& error) const;
  std::map<std::string, TaughtPosition> taught_;
  std::map<std::string, JointPosition> joint_positions_;
  std::map<std::string, Eigen::Isometry3d> in_base_;
  JointsToPose joints_to_pose_;
};

/// A parse of a position-data file.
struct PositionParse {
  PositionTable table;
  std::vector<Problem> problems;
  /// True when every line was understood.
  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// Parses position-data text; `file` names it in problems. Frames named by `in` must exist in the file.
PositionParse parse_positions(const std::string& text, const std::string& file);
/// Reads and parses a position-data file.
PositionParse load_positions(const std::string& path);

/// Checks that every position `program` names is taught, listed in `online` (computed by the device at
/// run time, such as `part`) or defined by an earlier FRAME; one problem per miss, with a did-you-mean hint.
std::vector<Problem> check_positions(const Program& program, const PositionTable& positions,
                                     const std::vector<std::string>& online);

}  // namespace cellnet::robot
