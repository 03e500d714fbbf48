// SPDX-License-Identifier: Apache-2.0
// The robot over its radio: target tracking to subgoals, blockage, replanning, radio drop-out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cellnet/mobile/motion_client.hpp"
#include "cellnet/mobile/obstacle_mapping.hpp"
#include "cellnet/mobile/path_planner.hpp"
#include "cellnet/mobile/simulated_radio.hpp"

namespace cellnet::mobile {
namespace {

/// A robot on `floor` behind a radio, its pose kept here, driven by a MotionClient.
struct Rig {
  Rig(const OccupancyMap& floor, RadioParams radio = {}, Pose start = {})
      : pose(start),
        link(radio, SimulatedRobot(floor), [this](const std::function<void(Pose&)>& change) { change(pose); }),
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

  Pose pose;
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

}  // namespace
}  // namespace cellnet::mobile
