// SPDX-License-Identifier: Apache-2.0
// The mobile robot's pose estimate (paper section 4.3) on a seeded simulated run of the carrying route:
// dead reckoning alone drifts with the distance driven; corrected by landmarks the estimate stays within a
// bound, and its drift estimate finds the gyro's. The robot steers by its estimate, never by the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cellnet/mobile/onboard_pose.hpp"
#include "cellnet/mobile/pose_estimator.hpp"
#include "cellnet/mobile/simulated_pose_sensors.hpp"

namespace cellnet::mobile {
namespace {

// The carrying route of mobile.pos: home, station, depository, home.
const std::array<Point, 4> ROUTE = {Point{2400, 800}, Point{5200, -1500}, Point{0, 0}, Point{0, 0}};
const std::vector<Landmark>& LANDMARKS = default_landmarks();

struct RunResult {
  double worst_error_mm = 0;        ///< after the first second
  double error_at_quarter_mm = 0;   ///< at a quarter of the distance
  double final_error_mm = 0;
  double distance_mm = 0;
  double final_sigma_mm = 0;
  double worst_error_over_sigma = 0;
  double drift_estimate = 0;
  int corrections = 0;
};

// Drives the route (the truth integrates the commanded speeds exactly), steering towards each waypoint by
// the estimate; sightings every 0.2 s when `landmarks`.
RunResult drive(bool landmarks, std::uint32_t seed) {
  const double dt = 0.02;
  SimulatedPoseSensors sensors({}, seed);
  Pose truth{0, 0, 0};
  PoseEstimator estimator(truth);
  RunResult out;
  std::size_t goal = 0;
  double t = 0;
  for (int step = 0; step < 200000 && goal < 3; ++step, t += dt) {
    const Pose e = estimator.pose();
    const Point target = ROUTE[goal];
    const double rho = distance({e.x, e.y}, target);
    if (rho < 20) {
      ++goal;
      continue;
    }
    const double alpha = wrap_angle(std::atan2(target.y - e.y, target.x - e.x) - e.theta);
    const double v = std::abs(alpha) > 0.5 ? 0.0 : std::min(400.0, 2 * rho);
    const double w = std::clamp(3 * alpha, -1.5, 1.5);
    const Pose before = truth;
    truth.theta = wrap_angle(truth.theta + w * dt);
    truth.x += v * dt * std::cos(before.theta + w * dt / 2);
    truth.y += v * dt * std::sin(before.theta + w * dt / 2);
    out.distance_mm += v * dt;
    const Odometry o = sensors.odometry(before, truth, dt);
    estimator.predict(o.left_mm, o.right_mm, o.gyro_rad_s, dt);
    if (landmarks && step % 10 == 0) {
      for (const auto& s : sensors.sightings(truth, LANDMARKS)) {
        out.corrections += estimator.correct(LANDMARKS[static_cast<std::size_t>(s.id - 1)], s) ? 1 : 0;
      }
    }
    const double error = distance({truth.x, truth.y}, {estimator.pose().x, estimator.pose().y});
    if (t > 1) {
      out.worst_error_mm = std::max(out.worst_error_mm, error);
      out.worst_error_over_sigma = std::max(out.worst_error_over_sigma, error / estimator.position_sigma_mm());
    }
    if (out.error_at_quarter_mm == 0 && out.distance_mm > 4000) out.error_at_quarter_mm = error;
    out.final_error_mm = error;
  }
  EXPECT_EQ(goal, 3u) << "the route was not finished";
  out.final_sigma_mm = estimator.position_sigma_mm();
  out.drift_estimate = estimator.gyro_drift();
  return out;
}

TEST(PoseEstimator, DeadReckoningAloneDriftsWithTheDistanceDriven) {
  const RunResult r = drive(false, 4);
  std::printf("no landmarks: %.0f mm driven, error %.1f mm after 4 m, %.1f mm at the end (sigma %.1f mm)\n",
              r.distance_mm, r.error_at_quarter_mm, r.final_error_mm, r.final_sigma_mm);
  EXPECT_GT(r.distance_mm, 10000);
  EXPECT_GT(r.final_error_mm, 2 * r.error_at_quarter_mm);
  EXPECT_GT(r.final_error_mm, 100);
  EXPECT_GT(r.final_sigma_mm, 50) << "the filter knows it is uncertain";
}

TEST(PoseEstimator, LandmarksKeepTheEstimateWithinTheBoundOverTheCarryingRoute) {
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const RunResult r = drive(true, seed);
    std::printf("seed %u: %d corrections, worst error %.1f mm (%.1f sigma), final %.1f mm, drift %.4f rad/s\n",
                seed, r.corrections, r.worst_error_mm, r.worst_error_over_sigma, r.final_error_mm, r.drift_estimate);
    EXPECT_GT(r.corrections, 100);
    EXPECT_LT(r.worst_error_mm, 30.0) << "seed " << seed;
    EXPECT_LT(r.final_error_mm, 20.0) << "seed " << seed;
    // The gyro drifts by 0.002 rad/s at the start: the landmarks make it observable.
    EXPECT_NEAR(r.drift_estimate, 0.002, 0.001) << "seed " << seed;
  }
}

TEST(PoseEstimator, AMisrecognisedLandmarkIsLeftOut) {
  PoseEstimator estimator({0, 0, 0});
  // Landmark 1 seen 1000 mm ahead, but the sighting says 3000 mm to the side: not what the estimate expects.
  EXPECT_FALSE(estimator.correct({1, {1000, 0}}, {1, 3000, 1.2}));
  EXPECT_NEAR(estimator.pose().x, 0, 1e-12);
  EXPECT_TRUE(estimator.correct({1, {1000, 0}}, {1, 1003, 0.001}));
}

TEST(PoseEstimator, ItsMemoryGoesOnWhereItLeftOff) {
  PoseEstimator first({100, 200, 0.3});
  first.predict(50, 60, 0.01, 0.1);
  first.correct(LANDMARKS[0], {1, 1500, 0.2});
  const PoseEstimator sut(first.memory(), EstimatorNoise{});
  EXPECT_EQ(sut.pose().x, first.pose().x);
  EXPECT_EQ(sut.pose().theta, first.pose().theta);
  EXPECT_EQ(sut.gyro_drift(), first.gyro_drift());
  EXPECT_EQ(sut.covariance(), first.covariance());
}

TEST(Landmarks, AreReadAsPointsNumberedInOrderOrNone) {
  std::vector<Landmark> marks;
  std::string error;
  ASSERT_TRUE(parse_landmarks("100,200; -50.5,7", marks, error)) << error;
  ASSERT_EQ(marks.size(), 2U);
  EXPECT_EQ(marks[1].id, 2);
  EXPECT_EQ(marks[1].at.x, -50.5);
  ASSERT_TRUE(parse_landmarks("none", marks, error));
  EXPECT_TRUE(marks.empty());
  EXPECT_FALSE(parse_landmarks("100,200;300", marks, error));
  EXPECT_NE(error.find("landmarks must be X,Y;X,Y;... (mm) or none, not '100,200;300' (landmark 2)"),
            std::string::npos)
      << error;
  EXPECT_FALSE(parse_landmarks("", marks, error));
}

}  // namespace
}  // namespace cellnet::mobile
