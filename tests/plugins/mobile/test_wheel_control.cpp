// SPDX-License-Identifier: Apache-2.0
// The PI wheel-velocity loop on simulated encoders, and the differential drive's kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cellnet/mobile/wheel_control.hpp"

namespace cellnet::mobile {
namespace {

TEST(WheelControl, PiLoopSettlesOnAStepWithinTwoPercentWithoutLargeOvershoot) {
  DifferentialDrive sut;
  sut.set_targets(8.0, -5.0);
  Pose pose;
  double peak = 0;
  // Uneven host steps, as a loaded machine gives them: the loop keeps its own fixed rate.
  for (double t = 0; t < 1.0; t += 0.0137) {
    sut.advance(0.0137, pose);
    peak = std::max(peak, sut.left().true_speed());
  }
  EXPECT_NEAR(sut.left().true_speed(), 8.0, 0.16);
  EXPECT_NEAR(sut.right().true_speed(), -5.0, 0.10);
  EXPECT_NEAR(sut.measured_left(), 8.0, 0.8);  // what the encoder sees, quantised
  EXPECT_LT(peak, 8.0 * 1.15);
}

TEST(WheelControl, PiLoopRisesToNinetyPercentWithinAQuarterSecond) {
  DifferentialDrive sut;
  sut.set_targets(10.0, 10.0);
  Pose pose;
  sut.advance(0.25, pose);
  EXPECT_GT(sut.left().true_speed(), 9.0);
}

TEST(WheelControl, StalledWheelsDoNotMoveTheRobot) {
  DifferentialDrive sut;
  sut.set_stalled(true);
  sut.set_targets(8.0, 8.0);
  Pose pose;
  sut.advance(1.0, pose);
  EXPECT_EQ(pose.x, 0.0);
  EXPECT_EQ(pose.y, 0.0);
}

TEST(WheelControl, InverseKinematicsGivesTheWheelSpeedsOfATangentAndAngularVelocity) {
  DifferentialDrive sut;
  double left = 0;
  double right = 0;
  sut.inverse_kinematics(300, 0.5, left, right);
  const auto& p = sut.params();
  EXPECT_NEAR(p.wheel_radius_mm * (left + right) / 2, 300, 1e-9);
  EXPECT_NEAR(p.wheel_radius_mm * (right - left) / p.track_mm, 0.5, 1e-9);
}

TEST(WheelControl, TheMotionDoesNotDependOnHowTheHostSlicesTime) {
  DifferentialDrive fine;
  DifferentialDrive coarse;
  fine.set_targets(6.0, 7.0);
  coarse.set_targets(6.0, 7.0);
  Pose a;
  Pose b;
  for (int i = 0; i < 1000; ++i) fine.advance(0.001, a);
  for (int i = 0; i < 10; ++i) coarse.advance(0.1, b);
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.y, b.y, 1e-6);
  EXPECT_NEAR(a.theta, b.theta, 1e-9);
  EXPECT_GT(a.x, 100.0);
}

}  // namespace
}  // namespace cellnet::mobile
