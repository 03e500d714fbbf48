// SPDX-License-Identifier: Apache-2.0
// The articulated arm's kinematics against known poses and itself: forward kinematics of the PUMA 560's
// textbook poses, forward(inverse(pose)) over random reachable poses of both presets, joint limits, targets
// out of reach and singular ones; and the arm on its simulated joints keeping a straight MOVES on the line,
// a MOVEC on its circle, and moving every joint together on a joint-interpolated MOVE.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>
#include <algorithm>

#include "cellnet/arm/articulated_servo.hpp"
#include "cellnet/arm/kinematics.hpp"
#include "cellnet/arm/motion_controller.hpp"
#include "cellnet/arm/trajectory.hpp"

namespace cellnet::arm {
namespace {

Kinematics preset(const char* name) {
  auto model = arm_model(name);
  EXPECT_TRUE(model.has_value()) << name;
  return Kinematics(*model);
}

double pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).norm(), (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

double joint_distance(const JointVector& a, const JointVector& b) {
  double worst = 0;
  for (std::size_t i = 0; i < joint_count; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(Kinematics, Puma560AtZeroJointsHasTheTextbookPose) {
  // Corke's PUMA 560 at qz: the arm straight out along x, the wrist centre at (a2 + a3, -d3, d4) from the
  // shoulder (the tool adds 100 mm along z, which points up at these joints).
  const auto k = preset("puma560");
  const Eigen::Isometry3d t = k.forward({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(t.translation().x(), 431.8 + 20.32, 1e-9);
  EXPECT_NEAR(t.translation().y(), -150.05, 1e-9);
  EXPECT_NEAR(t.translation().z(), 431.8 + 100, 1e-9);
  EXPECT_NEAR(t.linear()(2, 2), 1.0, 1e-12);
  // Joint 1 at 90 degrees turns all of it about z.
  const Eigen::Isometry3d turned = k.forward({90, 0, 0, 0, 0, 0});
  EXPECT_NEAR(turned.translation().x(), 150.05, 1e-9);
  EXPECT_NEAR(turned.translation().y(), 431.8 + 20.32, 1e-9);
}

void expect_round_trip(const char* name) {
  const auto k = preset(name);
  std::mt19937 rng(14);
  int checked = 0;
  int refused = 0;
  double worst_pose = 0;
  for (int n = 0; n < 2000; ++n) {
    JointVector q{};
    for (std::size_t i = 0; i < joint_count; ++i) {
      const auto& j = k.model().joints[i];
      q[i] = std::uniform_real_distribution<double>(j.min_deg + 1, j.max_deg - 1)(rng);
    }
    const Eigen::Isometry3d pose = k.forward(q);
    std::string error;
    const auto nearest = k.nearest(pose, q, error);
    if (!nearest) {
      // Only joints near a singularity may be refused: their own branch cannot take the pose.
      EXPECT_NE(error.find("singular"), std::string::npos) << error;
      ++refused;
      continue;
    }
    ++checked;
    EXPECT_LT(joint_distance(*nearest, q), 1e-6);
    const auto result = k.inverse(pose, q);
    EXPECT_FALSE(result.solutions.empty());
    for (const auto& s : result.solutions) {
      worst_pose = std::max(worst_pose, pose_error(k.forward(s), pose));
      EXPECT_EQ(k.check_limits(s), "");
    }
  }
  EXPECT_LE(worst_pose, 1e-9);
  EXPECT_GT(checked, 1700) << refused << " refused as singular";
  std::printf("%s: %d poses, worst |forward(inverse(pose)) - pose| = %.3g (mm / rotation entry), %d singular\n", name,
              checked, worst_pose, refused);
}

TEST(Kinematics, ForwardOfEveryInverseSolutionIsThePoseForPuma560) { expect_round_trip("puma560"); }
TEST(Kinematics, ForwardOfEveryInverseSolutionIsThePoseForKr6R900) { expect_round_trip("kr6_r900"); }

TEST(Kinematics, AReachablePoseAwayFromSingularitiesHasEightSolutionsWithoutLimits) {
  auto model = *arm_model("puma560");
  for (auto& j : model.joints) j.min_deg = -360, j.max_deg = 360;
  const Kinematics k(model);
  const auto result = k.inverse(k.forward({20, 40, -150, 30, -60, 10}));
  EXPECT_EQ(result.solutions.size(), 8u) << result.error;
}

TEST(Kinematics, ATargetOutOfReachIsRefusedSayingSo) {
  const auto k = preset("puma560");
  const Eigen::Isometry3d far(Eigen::Translation3d(1500, 0, 0));
  const auto result = k.inverse(far);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_NE(result.error.find("unreachable"), std::string::npos) << result.error;
}

void expect_refused_as(const JointVector& q, const std::string& what) {
  const auto k = preset("puma560");
  std::string error;
  EXPECT_FALSE(k.nearest(k.forward(q), q, error).has_value());
  EXPECT_NE(error.find(what), std::string::npos) << error;
}

TEST(Kinematics, WristSingularityIsRefused) { expect_refused_as({10, 30, -160, 0, 0.5, 0}, "wrist singularity"); }
TEST(Kinematics, StretchedElbowIsRefused) { expect_refused_as({10, 30, -87.3, 0, -60, 0}, "elbow singularity"); }

TEST(Kinematics, ShoulderSingularityIsRefused) {
  const auto k = preset("kr6_r900");
  // The wrist centre straight above joint 1's axis.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 900);
  const auto result = k.inverse(pose);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_NE(result.error.find("shoulder singularity"), std::string::npos) << result.error;
}

TEST(Kinematics, ASolutionBeyondAJointsTravelIsLeftOutAndNamed) {
  auto model = *arm_model("puma560");
  const Kinematics full(model);
  const Eigen::Isometry3d pose = full.forward({150, 40, -150, 30, -60, 10});
  model.joints[0].min_deg = -90;
  model.joints[0].max_deg = 90;
  const Kinematics limited(model);
  const auto result = limited.inverse(pose);
  for (const auto& s : result.solutions) EXPECT_EQ(limited.check_limits(s), "");
  EXPECT_LT(result.solutions.size(), full.inverse(pose).solutions.size());
  EXPECT_NE(limited.check_limits({150, 0, 0, 0, 0, 0}).find("joint 1 at 150"), std::string::npos);
}

TEST(Kinematics, UnknownPresetIsNone) { EXPECT_FALSE(arm_model("puma").has_value()); }

double distance_to_line(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = (b - a).normalized();
  const Eigen::Vector3d r = p - a;
  return (r - r.dot(d) * d).norm();
}

class ArticulatedArm : public ::testing::TestWithParam<const char*> {};

TEST_P(ArticulatedArm, StraightMovesStaysWithinHalfAMillimetreOfTheLine) {
  const auto model = *arm_model(GetParam());
  const ArmLimits limits;
  const AxisVector start{250, 0, 300, 0};
  const AxisVector target{520, -130, 40, 60};
  std::string error;
  auto servo = ArticulatedServo::make(model, model.base, start, {}, error);
  ASSERT_TRUE(servo) << error;
  MotionController sut(*servo, limits);
  ASSERT_EQ(sut.start(Segment::straight(start, target, limits, 1.0), false), "");
  double worst = 0;
  const Eigen::Vector3d a(start[0], start[1], start[2]);
  const Eigen::Vector3d b(target[0], target[1], target[2]);
  for (int tick = 0; tick < 30000 && sut.state() == MotionState::MOVING; ++tick) {
    sut.step(sut.settings().control_period_s);
    const AxisVector q = sut.pose();
    worst = std::max(worst, distance_to_line({q[0], q[1], q[2]}, a, b));
  }
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  const AxisVector end = sut.pose();
  EXPECT_LE((Eigen::Vector3d(end[0], end[1], end[2]) - b).norm(), sut.settings().tolerance_mm);
  EXPECT_LE(std::abs(end[3] - target[3]), sut.settings().tolerance_deg);
  EXPECT_LT(worst, 0.5);
  std::printf("%s: straight MOVES at full speed, worst distance from the line %.3f mm\n", GetParam(), worst);
}

TEST_P(ArticulatedArm, ATargetOutOfReachIsRefusedBeforeTheArmMoves) {
  const auto model = *arm_model(GetParam());
  ArmLimits limits;
  for (auto& axis : limits.axes) axis.min = -5000, axis.max = 5000;
  const AxisVector start{250, 0, 300, 0};
  std::string error;
  auto servo = ArticulatedServo::make(model, model.base, start, {}, error);
  ASSERT_TRUE(servo) << error;
  MotionController sut(*servo, limits);
  const std::string refused = sut.start(Segment::straight(start, {250, 0, 1800, 0}, limits, 1.0), false);
  EXPECT_NE(refused.find("unreachable"), std::string::npos) << refused;
  EXPECT_EQ(sut.state(), MotionState::FAILED);
  EXPECT_EQ(servo->joints(), ArticulatedServo::make(model, model.base, start, {}, error)->joints());
}

TEST_P(ArticulatedArm, CircularMovecStaysWithinHalfAMillimetreOfTheCircle) {
  const auto model = *arm_model(GetParam());
  const ArmLimits limits;
  const AxisVector start{400, -150, 200, 0};
  const AxisVector via{550, 0, 200, 0};
  const AxisVector target{400, 150, 200, 0};
  std::string error;
  auto servo = ArticulatedServo::make(model, model.base, start, {}, error);
  ASSERT_TRUE(servo) << error;
  MotionController sut(*servo, limits);
  Segment arc;
  ASSERT_TRUE(Segment::circular(start, via, target, false, limits, 1.0, arc));
  ASSERT_EQ(sut.start(arc, false), "");
  double worst = 0;
  for (int tick = 0; tick < 30000 && sut.state() == MotionState::MOVING; ++tick) {
    sut.step(sut.settings().control_period_s);
    const AxisVector q = sut.pose();
    worst = std::max(worst, std::abs((Eigen::Vector3d(q[0], q[1], q[2]) - arc.centre()).norm() - arc.radius()));
  }
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  const AxisVector end = sut.pose();
  EXPECT_LE((Eigen::Vector3d(end[0], end[1], end[2]) - Eigen::Vector3d(target[0], target[1], target[2])).norm(),
            sut.settings().tolerance_mm);
  EXPECT_LT(worst, 0.5);
  std::printf("%s: MOVEC at full speed, worst distance from the circle %.3f mm\n", GetParam(), worst);
}

// The time at which each joint of `history` that turns by a degree or more first covered `share` of its way
// from the first to the last entry (a joint that stays put has no way to share).
std::vector<double> times_to_cover(const std::vector<JointVector>& history, double share, double period) {
  std::vector<double> out;
  const JointVector& from = history.front();
  const JointVector& to = history.back();
  for (std::size_t i = 0; i < joint_count; ++i) {
    if (std::abs(to[i] - from[i]) < 1) continue;
    std::size_t k = 0;
    while (k + 1 < history.size() && std::abs(history[k][i] - from[i]) < share * std::abs(to[i] - from[i])) ++k;
    out.push_back(static_cast<double>(k) * period);
  }
  return out;
}

TEST_P(ArticulatedArm, JointInterpolatedMoveTurnsEveryJointMonotonelyAndTogetherToTheTarget) {
  const auto model = *arm_model(GetParam());
  const ArmLimits limits;
  const AxisVector start{250, 0, 300, 0};
  const AxisVector target{300, 320, 120, -70};
  std::string error;
  auto servo = ArticulatedServo::make(model, model.base, start, {}, error);
  ASSERT_TRUE(servo) << error;
  const auto to = servo->joints_at(target, error);
  ASSERT_TRUE(to) << error;
  MotionController sut(*servo, limits);
  ASSERT_EQ(sut.joint_space(), servo.get());
  const Segment move = Segment::joint_interpolated(*servo, servo->joints(), *to, start[3], 1.0);
  ASSERT_EQ(move.kind(), PathKind::JOINT);
  ASSERT_EQ(sut.start(move, false), "");
  // The plan: no joint faster than its planned share of its drive's limit.
  const double period = sut.settings().control_period_s;
  for (double t = 0; t < move.duration(); t += period) {
    const JointVector a = move.joints_at(t);
    const JointVector b = move.joints_at(t + period);
    for (std::size_t i = 0; i < joint_count; ++i) {
      ASSERT_LE(std::abs(b[i] - a[i]) / period, planned_velocity_share * model.joints[i].max_velocity * 1.001)
          << "joint " << i + 1 << " at " << t << " s";
    }
  }
  std::vector<JointVector> history{servo->joints()};
  double worst_backwards = 0;
  for (int tick = 0; tick < 30000 && sut.state() == MotionState::MOVING; ++tick) {
    sut.step(period);
    const JointVector& q = servo->joints();
    for (std::size_t i = 0; i < joint_count; ++i) {
      const double direction = (*to)[i] >= history.front()[i] ? 1.0 : -1.0;
      worst_backwards = std::max(worst_backwards, direction * (history.back()[i] - q[i]));
    }
    history.push_back(q);
  }
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  // The tool at the target, every joint at its target angle.
  const AxisVector end = sut.pose();
  EXPECT_LE((Eigen::Vector3d(end[0], end[1], end[2]) - Eigen::Vector3d(target[0], target[1], target[2])).norm(),
            sut.settings().tolerance_mm);
  EXPECT_LE(std::abs(end[3] - target[3]), sut.settings().tolerance_deg);
  EXPECT_LT(joint_distance(servo->joints(), *to), 0.1);
  // Monotone: no joint turns back by more than the drives' settling (five hundredths of a degree).
  EXPECT_LT(worst_backwards, 0.05);
  // Together: every joint is halfway, and nine tenths of the way, at the same instant within 2 % of the motion.
  for (const double share : {0.5, 0.9}) {
    const auto times = times_to_cover(history, share, period);
    const auto [first, last] = std::minmax_element(times.begin(), times.end());
    EXPECT_LE(*last - *first, 0.02 * move.duration()) << share << " of the way";
    EXPECT_GE(times.size(), 4U);
  }
  std::printf("%s: joint-interpolated MOVE in %.3f s (planned %.3f s), end %.3f mm from the target, joints %.4f deg "
              "from theirs, worst turn back %.4f deg\n",
              GetParam(), static_cast<double>(history.size() - 1) * period, move.duration(),
              (Eigen::Vector3d(end[0], end[1], end[2]) - Eigen::Vector3d(target[0], target[1], target[2])).norm(),
              joint_distance(servo->joints(), *to), worst_backwards);
}

TEST_P(ArticulatedArm, AJointTargetOnAnotherConfigurationIsRefused) {
  const auto model = *arm_model(GetParam());
  const AxisVector start{250, 0, 300, 0};
  std::string error;
  auto servo = ArticulatedServo::make(model, model.base, start, {}, error);
  ASSERT_TRUE(servo) << error;
  EXPECT_EQ(servo->check_joints(servo->joints()), "");
  const auto all = servo->kinematics().inverse(model.base.inverse() * tool_pose(start), servo->joints());
  int refused = 0;
  for (const auto& q : all.solutions) {
    if (joint_distance(q, servo->joints()) < 1e-6) continue;
    const std::string why = servo->check_joints(q);
    EXPECT_NE(why, "");
    refused += why.find("another configuration") != std::string::npos ? 1 : 0;
  }
  EXPECT_GT(refused, 0);
  JointVector beyond = servo->joints();
  beyond[1] = model.joints[1].max_deg + 5;
  EXPECT_NE(servo->check_joints(beyond).find("joint 2"), std::string::npos) << servo->check_joints(beyond);
}

INSTANTIATE_TEST_SUITE_P(Presets, ArticulatedArm, ::testing::Values("puma560", "kr6_r900"));

}  // namespace
}  // namespace cellnet::arm
