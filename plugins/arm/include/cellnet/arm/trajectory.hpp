// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Trajectory segments in the task coordinate system (paper section 4.2): free (point to point, or
/// joint-interpolated on an articulated arm), straight, circular; each a time law along its path with the
/// arm's velocity and acceleration limits.

#include <Eigen/Core>
#include <vector>

#include "cellnet/arm/joint_space.hpp"
#include "cellnet/arm/servo.hpp"

namespace cellnet::arm {

/// The kinds of path: the task axes each on its own law, the joints together, a line, an arc.
enum class PathKind { POINT_TO_POINT, STRAIGHT, CIRCULAR, JOINT };

/// Where the tool should be at one instant, and how fast it should move.
struct Setpoint {
  AxisVector position{};
  AxisVector velocity{};
};

/// Share of the axes' limits a planned path uses: the rest is the tracking controller's room to correct.
inline constexpr double planned_velocity_share = 0.9;
inline constexpr double planned_acceleration_share = 0.5;

/// A trapezoidal (or triangular) time law over a distance, from rest to `end_velocity`.
struct Profile {
  double distance = 0;
  double velocity = 1;
  double acceleration = 1;
  double end_velocity = 0;     ///< speed left at the end: above 0 the motion continues into the next one
  /// Travel time.
  [[nodiscard]] double duration() const;
  /// Distance covered at `t` and the speed then.
  void at(double t, double& s, double& v) const;
};

/// One motion from a start pose to an end pose (x, y, z mm; yaw degrees).
class Segment {
 public:
  /// Every axis on its own time law at `speed` (0..1] of its limit: fast, the path is not straight.
  static Segment point_to_point(const AxisVector& start, const AxisVector& end, const ArmLimits& limits, double speed);
  /// Every joint of `space` from `from` to `to` on one time law: all start and end together, none beyond
  /// `speed` (0..1] of its planned velocity and acceleration share; the tool's path is the forward
  /// kinematics of the interpolated joints. `space` must outlive the segment (it is the arm's servo).
  /// The tool's yaw at `from` is taken nearest to `near_yaw` (where the last motion left the wrist).
  static Segment joint_interpolated(const JointSpace& space, const JointVector& from, const JointVector& to,
                                    double near_yaw, double speed);
  /// A straight line; the speed along it is `speed` of what the slowest axis allows; yaw turns in step.
  static Segment straight(const AxisVector& start, const AxisVector& end, const ArmLimits& limits, double speed);
  /// A circular arc from start through via to end. With `face_centre` the wrist turns with the arc,
  /// keeping the tool's angle to the centre; otherwise the yaw stays fixed at the start's.
  /// False when the three points lie on one line.
  static bool circular(const AxisVector& start, const AxisVector& via, const AxisVector& end, bool face_centre,
                       const ArmLimits& limits, double speed, Segment& out);

  /// This segment braking only down to `corner_speed` at its end (CONTINUE): it hands over moving.
  [[nodiscard]] Segment continuing(double corner_speed) const;

  /// The kind of path.
  [[nodiscard]] PathKind kind() const { return kind_; }
  /// Planned travel time.
  [[nodiscard]] double duration() const { return duration_; }
  /// The pose at the start of the path.
  [[nodiscard]] const AxisVector& start() const { return start_; }
  /// The pose at the end of the path.
  [[nodiscard]] const AxisVector& end() const { return end_; }
  /// The set-point at `t` (clamped to [0, duration]).
  [[nodiscard]] Setpoint at(double t) const;
  /// Unit tangent of a straight path (x, y, z), zero otherwise.
  [[nodiscard]] const Eigen::Vector3d& direction() const { return direction_; }
  /// The joints at `t` of a joint-interpolated path (clamped to [0, duration]); zero for the other kinds.
  [[nodiscard]] JointVector joints_at(double t) const;
  /// Circle centre and radius of a circular path.
  [[nodiscard]] const Eigen::Vector3d& centre() const { return centre_; }
  /// Circle radius of a circular path.
  [[nodiscard]] double radius() const { return radius_; }

 private:
  PathKind kind_ = PathKind::POINT_TO_POINT;
  AxisVector start_{};
  AxisVector end_{};
  double duration_ = 0;
  std::array<Profile, axis_count> axis_profiles_{};  // point to point
  Profile path_profile_;                              // straight, circular: along the path; joint: fraction
  const JointSpace* space_ = nullptr;                 // joint: the arm's joints
  JointVector joint_from_{};
  JointVector joint_to_{};
  static constexpr std::size_t yaw_hint_count = 65;
  std::vector<double> yaw_hints_;                     // joint: the tool's yaw at 64 steps of the way
  [[nodiscard]] JointVector joints_of(double fraction) const;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_ = Eigen::Vector3d::Zero();       // circle plane: start radius direction
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero();       // in plane, 90 degrees on towards the via point
  double radius_ = 0;
  double sweep_rad_ = 0;
  bool face_centre_ = false;
};

}  // namespace cellnet::arm
