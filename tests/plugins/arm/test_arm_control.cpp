// SPDX-License-Identifier: Apache-2.0
// The arm's control laws on their own: simulated drives, the tracking controller, each kind of path.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cellnet/arm/motion_controller.hpp"
#include "cellnet/arm/servo.hpp"
#include "cellnet/arm/trajectory.hpp"

namespace cellnet::arm {
namespace {

Eigen::Vector3d xyz(const AxisVector& v) { return {v[0], v[1], v[2]}; }

double distance_to_line(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = (b - a).normalized();
  const Eigen::Vector3d r = p - a;
  return (r - r.dot(d) * d).norm();
}

/// Runs `sut` until its motion ends (or 60 s), calling `watch` each control period; returns the time.
template <typename Watch>
double run(MotionController& sut, Watch watch) {
  double t = 0;
  while (sut.state() == MotionState::MOVING && t < 60) {
    sut.step(sut.settings().control_period_s);
    t += sut.settings().control_period_s;
    watch(sut.pose());
  }
  return t;
}

TEST(ArmControl, StraightLineReachesTheTaughtPointWithinToleranceAndStaysOnTheLine) {
  const ArmLimits limits;
  const AxisVector start{250, 0, 300, 0};
  const AxisVector target{520, -130, 40, 60};
  SimServo servo(limits, start);
  MotionController sut(servo, limits);
  ASSERT_EQ(sut.start(Segment::straight(start, target, limits, 1.0), false), "");
  double worst = 0;
  run(sut, [&](const AxisVector& q) { worst = std::max(worst, distance_to_line(xyz(q), xyz(start), xyz(target))); });
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  EXPECT_LE((xyz(sut.pose()) - xyz(target)).norm(), sut.settings().tolerance_mm);
  EXPECT_LE(std::abs(sut.pose()[3] - target[3]), sut.settings().tolerance_deg);
  // Errors across the line are compensated: the tool stays within a millimetre of it at full speed.
  EXPECT_LT(worst, 1.0);
}

TEST(ArmControl, PointToPointMovesEveryAxisOnItsOwnAndReachesTheTarget) {
  const ArmLimits limits;
  // y and z have little to go and arrive long before x: the free path is far from the straight line.
  const AxisVector start{100, -300, 400, 0};
  const AxisVector target{700, -250, 350, 0};
  SimServo servo_a(limits, start);
  MotionController ptp(servo_a, limits);
  ASSERT_EQ(ptp.start(Segment::point_to_point(start, target, limits, 1.0), false), "");
  double worst = 0;
  const double t_ptp = run(ptp, [&](const AxisVector& q) { worst = std::max(worst, distance_to_line(xyz(q), xyz(start), xyz(target))); });
  ASSERT_EQ(ptp.state(), MotionState::DONE) << ptp.failure();
  EXPECT_LE((xyz(ptp.pose()) - xyz(target)).norm(), ptp.settings().tolerance_mm);
  EXPECT_GT(worst, 10.0);  // each axis on its own time law: a free path
  // Each axis at its own limit: as fast as the slowest axis allows.
  const Profile x{600, planned_velocity_share * limits.axes[0].max_velocity,
                  planned_acceleration_share * limits.axes[0].max_acceleration};
  EXPECT_NEAR(t_ptp, x.duration(), 0.2);
}

TEST(ArmControl, CircularPathStaysOnTheCircleWithTheToolFacingTheCentre) {
  const ArmLimits limits;
  // A half circle of radius 100 about (400, 100, 200) in the horizontal plane.
  const AxisVector start{500, 100, 200, -180};
  const AxisVector via{400, 200, 200, 0};
  const AxisVector end{300, 100, 200, 0};
  Segment arc;
  ASSERT_TRUE(Segment::circular(start, via, end, true, limits, 0.5, arc));
  EXPECT_NEAR(arc.radius(), 100, 1e-9);
  SimServo servo(limits, start);
  MotionController sut(servo, limits);
  ASSERT_EQ(sut.start(arc, false), "");
  const Eigen::Vector3d centre(400, 100, 200);
  double worst_radius = 0;
  double worst_facing = 0;
  run(sut, [&](const AxisVector& q) {
    worst_radius = std::max(worst_radius, std::abs((xyz(q) - centre).norm() - 100));
    // The tool started at yaw -180 pointing at the centre from +x; it keeps pointing there.
    const double to_centre = std::atan2(centre.y() - q[1], centre.x() - q[0]) * 180 / M_PI;
    double off = std::remainder(q[3] - to_centre, 360.0);
    worst_facing = std::max(worst_facing, std::abs(off));
  });
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  EXPECT_LE((xyz(sut.pose()) - xyz(end)).norm(), sut.settings().tolerance_mm);
  EXPECT_LT(worst_radius, 1.0);
  EXPECT_LT(worst_facing, 2.0);
  EXPECT_NEAR(sut.pose()[3], 0, 1.0);  // turned half a circle with the arc
}

TEST(ArmControl, CircularPathWithFixedOrientationKeepsTheYaw) {
  const ArmLimits limits;
  const AxisVector start{500, 100, 200, 30};
  Segment arc;
  ASSERT_TRUE(Segment::circular(start, {400, 200, 250, 0}, {300, 100, 300, 0}, false, limits, 1.0, arc));
  SimServo servo(limits, start);
  MotionController sut(servo, limits);
  ASSERT_EQ(sut.start(arc, false), "");
  double worst_yaw = 0;
  double worst_radius = 0;
  run(sut, [&](const AxisVector& q) {
    worst_yaw = std::max(worst_yaw, std::abs(q[3] - 30));
    worst_radius = std::max(worst_radius, std::abs((xyz(q) - arc.centre()).norm() - arc.radius()));
  });
  ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
  EXPECT_LT(worst_yaw, 0.1);
  EXPECT_LT(worst_radius, 1.0);
}

TEST(ArmControl, CollinearPointsMakeNoCircle) {
  Segment arc;
  EXPECT_FALSE(Segment::circular({0, 0, 0, 0}, {1, 1, 1, 0}, {2, 2, 2, 0}, false, ArmLimits{}, 1.0, arc));
}

TEST(ArmControl, TargetBeyondAnAxisLimitFails) {
  const ArmLimits limits;
  const AxisVector start{250, 0, 300, 0};
  SimServo servo(limits, start);
  MotionController sut(servo, limits);
  const auto refused = sut.start(Segment::straight(start, {250, 0, 600, 0}, limits, 1.0), false);
  EXPECT_EQ(refused, "target z = 600 is outside the axis' travel [-50, 450]");
  EXPECT_EQ(sut.state(), MotionState::FAILED);
}

TEST(ArmControl, AxisRunningIntoItsEndStopFails) {
  // The controller believes in more travel than the drive has: the drive's end stop ends the motion.
  ArmLimits believed;
  ArmLimits real;
  real.axes[0].max = 400;
  const AxisVector start{250, 0, 300, 0};
  SimServo servo(real, start);
  MotionController sut(servo, believed);
  ASSERT_EQ(sut.start(Segment::straight(start, {600, 0, 300, 0}, believed, 1.0), false), "");
  run(sut, [](const AxisVector&) {});
  EXPECT_EQ(sut.state(), MotionState::FAILED);
  EXPECT_EQ(sut.failure(), "axis x hit its end stop");
  EXPECT_LE(sut.pose()[0], 400);
}

TEST(ArmControl, TimeExceededFailsWhenTheDrivesCannotSettleWithinTolerance) {
  // Static friction swallows small velocity commands: the P loop stalls short of a tight tolerance.
  const ArmLimits limits;
  MotionSettings settings;
  settings.tolerance_mm = 0.01;
  const AxisVector start{250, 0, 300, 0};
  SimServo servo(limits, start, SimServoParams{0.02, 2.0});
  MotionController sut(servo, limits, settings);
  const auto segment = Segment::straight(start, {350, 0, 300, 0}, limits, 1.0);
  ASSERT_EQ(sut.start(segment, false), "");
  const double t = run(sut, [](const AxisVector&) {});
  EXPECT_EQ(sut.state(), MotionState::FAILED);
  EXPECT_EQ(sut.failure().substr(0, 14), "time exceeded:") << sut.failure();
  EXPECT_NEAR(t, settings.time_factor * segment.duration() + settings.time_margin_s, 0.01);
}

TEST(ArmControl, ContinuingMotionTurnsIntoTheNextSegmentWithoutStopping) {
  const ArmLimits limits;
  const AxisVector a{200, 0, 200, 0};
  const AxisVector b{400, 0, 200, 0};
  const AxisVector c{400, 200, 200, 0};
  double times[2] = {0, 0};
  double corner_speed[2] = {0, 0};
  for (int blend = 0; blend < 2; ++blend) {
    SimServo servo(limits, a);
    MotionController sut(servo, limits);
    ASSERT_EQ(sut.start(Segment::straight(a, b, limits, 1.0), blend == 1), "");
    times[blend] = run(sut, [](const AxisVector&) {});
    ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
    corner_speed[blend] = xyz(servo.velocities()).norm();
    ASSERT_EQ(sut.start(Segment::straight(b, c, limits, 1.0), false), "");
    times[blend] += run(sut, [](const AxisVector&) {});
    ASSERT_EQ(sut.state(), MotionState::DONE) << sut.failure();
    EXPECT_LE((xyz(sut.pose()) - xyz(c)).norm(), sut.settings().tolerance_mm);
  }
  EXPECT_LE(corner_speed[0], 5.0);   // stopped at the corner
  EXPECT_GT(corner_speed[1], 20.0);  // still moving: it turns into the next segment
  EXPECT_LT(times[1], times[0]);
}

}  // namespace
}  // namespace cellnet::arm
