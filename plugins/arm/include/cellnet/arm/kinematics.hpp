// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Kinematics of a six-axis articulated arm with a spherical wrist (paper Fig. 16, section 5's "joint
/// angles"): Denavit-Hartenberg parameters, forward kinematics, every closed-form inverse solution (shoulder,
/// elbow and wrist branches), joint limits and the three singularities. Pure functions on values: thread-safe.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cellnet::arm {

/// Joints of an articulated arm.
inline constexpr std::size_t joint_count = 6;
/// One angle (degrees) or rate per joint.
using JointVector = std::array<double, joint_count>;

/// One link in standard Denavit-Hartenberg form: Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = joint + offset;
/// with the joint's travel and its drive's limits.
struct DhJoint {
  double a_mm = 0;
  double alpha_deg = 0;
  double d_mm = 0;
  double offset_deg = 0;
  double min_deg = -180;
  double max_deg = 180;
  double max_velocity = 180;       ///< deg/s
  double max_acceleration = 1000;  ///< deg/s^2
};

/// An arm given by its kinematic parameters, and where it stands in the cell by default.
struct ArmModel {
  std::string name;
  std::array<DhJoint, joint_count> joints;
  double tool_mm = 0;        ///< flange to the tool point, along the last joint's axis
  JointVector ready{};       ///< the joints the simulated arm starts from: they choose its branch (elbow up...)
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< the robot's base in the arm's task frame
};

/// The shipped presets: "puma560" and "kr6_r900"; nullopt for another name.
std::optional<ArmModel> arm_model(std::string_view name);
/// The presets' names, `|`-separated (for a parameter's choices and messages).
const char* arm_model_names();

/// How close to a singularity a pose may come before it is refused.
struct SingularityMargins {
  double shoulder_mm = 20;  ///< the wrist centre this close to joint 1's axis
  double elbow_deg = 2;     ///< the elbow this close to stretched or folded
  double wrist_deg = 2;     ///< joint 5 this close to 0 (axes 4 and 6 line up)
};

/// Inverse kinematics' answer: the solutions within the joint limits, or why there is none.
struct InverseResult {
  std::vector<JointVector> solutions;
  std::string error;  ///< "" when there are solutions: unreachable, singular, or outside the joints' limits
};

/// Forward and inverse kinematics of one ArmModel in its base frame (mm, degrees; the tool point's pose).
class Kinematics {
 public:
  /// Asserts the spherical wrist and the shoulder structure the closed form needs (a programming error).
  explicit Kinematics(ArmModel model, SingularityMargins margins = {});

  /// The tool point's pose in the base frame at joints `q`.
  [[nodiscard]] Eigen::Isometry3d forward(const JointVector& q) const;
  /// Every solution (up to 8) for the tool pose `pose`, each joint within its limits and as near to `near`
  /// as the limits allow (a joint of more than 360 degrees travel has several equal choices).
  [[nodiscard]] InverseResult inverse(const Eigen::Isometry3d& pose, const JointVector& near = {}) const;
  /// The solution on the branch of `near` (its shoulder, elbow and wrist configuration: the arm never swings
  /// over to another on its own); nullopt with `error` set when that branch cannot take the pose.
  [[nodiscard]] std::optional<JointVector> nearest(const Eigen::Isometry3d& pose, const JointVector& near,
                                                   std::string& error) const;
  /// "" when every joint of `q` is within its travel; otherwise which one is not.
  [[nodiscard]] std::string check_limits(const JointVector& q) const;
  /// The arm's parameters.
  [[nodiscard]] const ArmModel& model() const { return model_; }

 private:
  /// One of the eight configurations: shoulder, elbow and wrist, each +1 or -1.
  struct Branch {
    int shoulder = 1;
    int elbow = 1;
    int wrist = 1;
    bool operator==(const Branch&) const = default;
  };
  /// One configuration's solution, or why it has none.
  struct Candidate {
    Branch branch;
    std::optional<JointVector> joints;
    std::string error;
  };
  [[nodiscard]] std::vector<Candidate> candidates(const Eigen::Isometry3d& pose, const JointVector& near) const;
  [[nodiscard]] Branch branch_of(const JointVector& q) const;

  ArmModel model_;
  SingularityMargins margins_;
};

}  // namespace cellnet::arm
