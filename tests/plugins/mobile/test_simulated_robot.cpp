// SPDX-License-Identifier: Apache-2.0
// The robot over its radio: target tracking to subgoals, blockage, replanning, radio drop-out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "cellnet/mobile/motion_client.hpp"
#include "cellnet/mobile/obstacle_mapping.hpp"
#include "cellnet/mobile/path_planner.hpp"
#include "cellnet/mobile/simulated_radio.hpp"

namespace cellnet::mobile {
namespace {

/// Landmarks every metre along the walls of a floor (X0,Y0)-(X1,Y1): the robot estimates its pose by them.
std::vector<Landmark> wall_marks(double x0, double y0, double x1, double y1) {
  std::vector<Landmark> marks;
  const auto add = [&](double x, double y) { marks.push_back({static_cast<int>(marks.size()) + 1, {x, y}}); };
  for (double x = x0; x <= x1; x += 1000) {
    add(x, y0);
    add(x, y1);
  }
  for (double y = y0 + 1000; y < y1; y += 1000) {
    add(x0, y);
    add(x1, y);
  }
  return marks;
}

PoseSensing sensing(std::vector<Landmark> marks, std::uint32_t seed) {
  PoseSensing out;
  out.landmarks = std::move(marks);
  out.seed = seed;
  return out;
}

/// A robot on `floor` behind a radio, its state kept here, driven by a MotionClient.
struct Rig {
  Rig(const OccupancyMap& floor, RadioParams radio = {}, Pose start = {},
      std::vector<Landmark> marks = wall_marks(0, 0, 8000, 3000), std::uint32_t seed = 1)
      : body{start, {}},
        link(radio, SimulatedRobot(floor, {}, {}, sensing(std::move(marks), seed)),
             [this](const std::function<void(RobotState&)>& change) { change(body); }),
        client(link, 1.0) {}

  /// Tracks to `target` until the motion ends or `limit` s pass; records the closest approach to `floor`.
  MotionOutcome track(Point target, double limit, const Rect* watch = nullptr) {
    Setpoint sp;
    sp.mode = MotionMode::TRACK;
    sp.target = target;
    sp.tolerance_mm = 30;
    client.start(sp, now);
    return run(limit, watch);
  }
  MotionOutcome turn(double rad, double limit) {
    Setpoint sp;
    sp.mode = MotionMode::TURN;
    sp.turn_rad = rad;
    client.start(sp, now);
    return run(limit, nullptr);
  }
  MotionOutcome run(double limit, const Rect* watch) {
    const double end = now + limit;
    for (; now < end; now += 0.01) {
      const auto outcome = client.poll(now);
      if (watch != nullptr) {
        // Exact distance from the robot's centre to the rectangle: the body must stay clear of it.
        const double dx = std::max({watch->x0 - pose.x, 0.0, pose.x - watch->x1});
        const double dy = std::max({watch->y0 - pose.y, 0.0, pose.y - watch->y1});
        closest = std::min(closest, std::hypot(dx, dy));
      }
      if (outcome != MotionOutcome::RUNNING) return outcome;
    }
    return MotionOutcome::RUNNING;
  }

  RobotState body;
  Pose& pose = body.truth;  ///< the true pose
  SimulatedRadioLink link;
  MotionClient client;
  double now = 0;
  double closest = 1e9;
};

TEST(SimulatedRobot, ReachesAGoalAroundAnObstacleAlongThePlannedSubgoals) {
  OccupancyMap floor(Rect{0, 0, 4000, 3000}, 50);
  const Rect obstacle{1800, 600, 2200, 2400};
  floor.add_obstacle(obstacle);
  Rig rig(floor, RadioParams{}, Pose{500, 1500, 0});
  const Point goal{3500, 1500};
  const auto subgoals = PathPlanner(floor, PlannerClearance{}).plan(Point{500, 1500}, goal);
  ASSERT_GE(subgoals.size(), 2U);
  for (const auto& s : subgoals) ASSERT_EQ(rig.track(s, 30, &obstacle), MotionOutcome::REACHED);
  EXPECT_LT(distance(Point{rig.pose.x, rig.pose.y}, goal), 40.0);
  EXPECT_GT(rig.closest, TrackingParams{}.robot_radius_mm) << "the robot's body touched the obstacle";
  EXPECT_LT(rig.closest, 600.0) << "the robot went round it in a wide berth";
}

TEST(SimulatedRobot, BlockedPathFailsTheTrackingThenANewSubgoalGetsAround) {
  OccupancyMap known(Rect{0, 0, 4000, 3000}, 50);
  OccupancyMap floor = known;
  floor.add_obstacle(Rect{1900, 1000, 2100, 2000});  // not on the map the planner has
  Rig rig(floor, RadioParams{}, Pose{500, 1500, 0});
  const Point goal{3500, 1500};
  auto route = PathPlanner(known, PlannerClearance{}).plan(Point{500, 1500}, goal);
  ASSERT_EQ(route.size(), 1U);  // straight through the unseen obstacle
  ASSERT_EQ(rig.track(route[0], 30), MotionOutcome::BLOCKED);
  EXPECT_LT(rig.pose.x, 1900 - TrackingParams{}.robot_radius_mm);
  // The trajectory controller maps what the sensors see, the robot turns in place, the route is re-planned.
  ASSERT_TRUE(rig.client.last_report());
  EXPECT_GT(map_seen_obstacles(known, *rig.client.last_report()), 0);
  for (int attempt = 0; attempt < 6; ++attempt) {
    route = PathPlanner(known, PlannerClearance{}).plan(Point{rig.pose.x, rig.pose.y}, goal);
    ASSERT_FALSE(route.empty());
    MotionOutcome outcome = MotionOutcome::REACHED;
    for (const auto& s : route) {
      outcome = rig.track(s, 30);
      if (outcome != MotionOutcome::REACHED) break;
    }
    if (outcome == MotionOutcome::REACHED) break;
    ASSERT_EQ(outcome, MotionOutcome::BLOCKED);
    map_seen_obstacles(known, *rig.client.last_report());
    ASSERT_EQ(rig.turn(1.57, 10), MotionOutcome::REACHED);
  }
  EXPECT_LT(distance(Point{rig.pose.x, rig.pose.y}, goal), 40.0);
}

TEST(SimulatedRobot, RadioDropOutTimesTheLinkOut) {
  OccupancyMap floor(Rect{0, 0, 8000, 3000}, 50);
  RadioParams radio;
  radio.dropout_start_s = 1.0;
  radio.dropout_s = 5.0;
  Rig rig(floor, radio, Pose{500, 1500, 0});
  const auto outcome = rig.track(Point{7500, 1500}, 10);
  EXPECT_EQ(outcome, MotionOutcome::LINK_LOST);
  // The last report came just before 1 s; the time-out is 1 s.
  EXPECT_GT(rig.now, 1.9);
  EXPECT_LT(rig.now, 2.2);
}

TEST(SimulatedRobot, LossyRadioStillDeliversTheSetpointAndTheRobotArrives) {
  OccupancyMap floor(Rect{0, 0, 4000, 3000}, 50);
  RadioParams radio;
  radio.loss = 0.4;
  radio.latency_s = 0.05;
  radio.seed = 7;
  Rig rig(floor, radio, Pose{500, 500, 0});
  EXPECT_EQ(rig.track(Point{3000, 2000}, 30), MotionOutcome::REACHED);
  EXPECT_LT(distance(Point{rig.pose.x, rig.pose.y}, Point{3000, 2000}), 60.0);
}

TEST(SimulatedRobot, StalledWheelsEndTheMotionWithNoProgress) {
  OccupancyMap floor(Rect{0, 0, 4000, 3000}, 50);
  Rig rig(floor, RadioParams{}, Pose{500, 500, 0});
  rig.link.robot().drive().set_stalled(true);
  EXPECT_EQ(rig.track(Point{3000, 500}, 10), MotionOutcome::NO_PROGRESS);
}

TEST(SimulatedRobot, TurnInPlaceTurnsByTheAngleWithoutMoving) {
  OccupancyMap floor(Rect{0, 0, 4000, 3000}, 50);
  Rig rig(floor, RadioParams{}, Pose{2000, 1500, 0.2});
  ASSERT_EQ(rig.turn(-1.2, 10), MotionOutcome::REACHED);
  EXPECT_NEAR(rig.pose.theta, 0.2 - 1.2, 0.05);
  EXPECT_NEAR(rig.pose.x, 2000, 1.0);
  EXPECT_NEAR(rig.pose.y, 1500, 1.0);
}

TEST(SimulatedRobot, TheCameraSeesHowFarThePathAheadIsClear) {
  OccupancyMap floor(Rect{0, 0, 4000, 3000}, 50);
  floor.add_obstacle(Rect{1500, 1300, 1600, 1700});
  const SimulatedRobot sut(floor);
  // The obstacle's face is 1000 mm ahead of the centre, 800 mm ahead of the robot's edge.
  EXPECT_NEAR(sut.camera_clear(Pose{500, 1500, 0}), 800, 51);
  // Turned away, the path is clear as far as the camera looks.
  EXPECT_EQ(sut.camera_clear(Pose{500, 1500, 1.57}), TrackingParams{}.camera_lookahead_mm);
  // The robot reports it next to the infrared ranges.
  RobotState robot{Pose{500, 1500, 0}, {}};
  EXPECT_NEAR(sut.report(0, robot).camera_clear_mm, 800, 51);
}

/// Drives the carrying route (home, station, depository, home) on the built-in floor along the planner's
/// subgoals, steering by the reports (the estimate); the worst and final distance of the robot's estimate
/// from the truth.
struct RouteRun {
  double worst_error_mm = 0;
  double error_after_4m_mm = 0;
  double final_error_mm = 0;
  double final_sigma_mm = 0;
  double driven_mm = 0;
  bool finished = false;
};

RouteRun drive_carrying_route(std::vector<Landmark> marks, std::uint32_t seed) {
  const auto& floor = OccupancyMap::default_floor();
  Rig rig(floor, RadioParams{}, Pose{0, 0, 0}, std::move(marks), seed);
  RouteRun out;
  Point last{0, 0};
  for (const Point goal : {Point{2400, 800}, Point{5200, -1500}, Point{0, 0}}) {
    const Pose at = rig.client.last_report() ? rig.client.last_report()->pose : rig.pose;
    for (const Point subgoal : PathPlanner(floor, PlannerClearance{}).plan({at.x, at.y}, goal)) {
      Setpoint sp;
      sp.mode = MotionMode::TRACK;
      sp.target = subgoal;
      sp.tolerance_mm = 30;
      rig.client.start(sp, rig.now);
      const double end = rig.now + 60;
      MotionOutcome outcome = MotionOutcome::RUNNING;
      for (; rig.now < end && outcome == MotionOutcome::RUNNING; rig.now += 0.01) {
        outcome = rig.client.poll(rig.now);
        out.driven_mm += distance(last, {rig.pose.x, rig.pose.y});
        last = {rig.pose.x, rig.pose.y};
        // The robot's estimate now against the truth now (a report is up to 70 ms old when it arrives).
        const Pose believed = OnBoardPose::believed(rig.body.estimate, rig.pose);
        if (const auto& report = rig.client.last_report()) {
          const double error = distance({believed.x, believed.y}, {rig.pose.x, rig.pose.y});
          out.worst_error_mm = std::max(out.worst_error_mm, error);
          if (out.error_after_4m_mm == 0 && out.driven_mm > 4000) out.error_after_4m_mm = error;
          out.final_error_mm = error;
          out.final_sigma_mm = report->position_sigma_mm;
        }
      }
      if (outcome != MotionOutcome::REACHED) return out;
    }
  }
  out.finished = true;
  return out;
}

TEST(SimulatedRobot, SteeringByItsEstimateTheRobotStaysWithinTheBoundOverTheCarryingRoute) {
  for (const std::uint32_t seed : {1U, 2U, 3U}) {
    const RouteRun r = drive_carrying_route(default_landmarks(), seed);
    std::printf("seed %u: %.0f mm driven, worst error of the estimate %.1f mm, final %.1f mm (sigma %.1f mm)\n",
                seed, r.driven_mm, r.worst_error_mm, r.final_error_mm, r.final_sigma_mm);
    ASSERT_TRUE(r.finished) << "seed " << seed;
    EXPECT_GT(r.driven_mm, 10000);
    EXPECT_LT(r.worst_error_mm, 40.0) << "seed " << seed;
    // The robot's pose is its estimate, not the truth.
    EXPECT_GT(r.worst_error_mm, 0.5) << "seed " << seed;
    EXPECT_GT(r.final_sigma_mm, 0.5) << "seed " << seed;
  }
}

TEST(SimulatedRobot, WithoutLandmarksItsEstimateDriftsWithTheDistanceDriven) {
  const RouteRun r = drive_carrying_route({}, 4);
  std::printf("no landmarks: %.0f mm driven, error %.1f mm after 4 m, %.1f mm at the end (sigma %.1f mm)\n",
              r.driven_mm, r.error_after_4m_mm, r.final_error_mm, r.final_sigma_mm);
  ASSERT_TRUE(r.finished);
  EXPECT_GT(r.final_error_mm, 2 * r.error_after_4m_mm);
  EXPECT_GT(r.final_error_mm, 60.0);
  EXPECT_GT(r.final_sigma_mm, 30.0) << "the robot knows it is uncertain";
}

}  // namespace
}  // namespace cellnet::mobile
