// SPDX-License-Identifier: Apache-2.0
// The global path planner: subgoals around obstacles, none through them.
#include <gtest/gtest.h>

#include "cellnet/mobile/path_planner.hpp"

namespace cellnet::mobile {
namespace {

/// True when the straight leg a-b keeps `clearance` mm from every occupied cell of `map`.
bool keeps_clear(const OccupancyMap& map, Point a, Point b, double clearance) {
  const OccupancyMap grown = map.inflated(clearance);
  for (int i = 0; i <= 200; ++i) {
    const double f = i / 200.0;
    if (grown.occupied(Point{a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f})) return false;
  }
  return true;
}

TEST(PathPlanner, SubgoalsLeadAroundAnObstacleOnTheStraightLine) {
  OccupancyMap map(Rect{0, 0, 4000, 3000}, 50);
  map.add_obstacle(Rect{1800, 600, 2200, 2400});
  const Point start{500, 1500};
  const Point goal{3500, 1500};
  ASSERT_FALSE(keeps_clear(map, start, goal, 0));
  PathPlanner sut(map, PlannerClearance{});
  const auto subgoals = sut.plan(start, goal);
  ASSERT_GE(subgoals.size(), 2U);
  EXPECT_NEAR(subgoals.back().x, goal.x, 1e-9);
  EXPECT_NEAR(subgoals.back().y, goal.y, 1e-9);
  Point from = start;
  for (const auto& s : subgoals) {
    EXPECT_TRUE(keeps_clear(map, from, s, 200)) << "leg to " << s.x << "," << s.y;
    from = s;
  }
}

TEST(PathPlanner, OpenFloorNeedsOneStraightLeg) {
  OccupancyMap map(Rect{0, 0, 4000, 3000}, 50);
  const auto subgoals = PathPlanner(map, PlannerClearance{}).plan(Point{600, 600}, Point{3000, 2200});
  EXPECT_EQ(subgoals.size(), 1U);
}

TEST(PathPlanner, NoSubgoalsWhenTheGoalIsWalledIn) {
  OccupancyMap map(Rect{0, 0, 4000, 3000}, 50);
  map.add_obstacle(Rect{2500, 0, 2700, 3000});
  EXPECT_TRUE(PathPlanner(map, PlannerClearance{}).plan(Point{500, 1500}, Point{3500, 1500}).empty());
}

TEST(PathPlanner, MapFileIsReadAndItsMistakesNamed) {
  OccupancyMap map = OccupancyMap::default_floor();
  std::string error;
  ASSERT_TRUE(OccupancyMap::parse("bounds 0 0 2000 1000\ncell 25\nobstacle 900 0 1100 600 # a post\n", "f.map", map,
                                  error))
      << error;
  EXPECT_TRUE(map.occupied(Point{1000, 300}));
  EXPECT_FALSE(map.occupied(Point{1000, 800}));
  EXPECT_TRUE(map.occupied(Point{2100, 500}));  // outside the bounds: a wall
  EXPECT_FALSE(OccupancyMap::parse("cell 25\nobstacel 1 2 3 4\n", "f.map", map, error));
  EXPECT_EQ(error, "f.map:2: unknown key 'obstacel' (expected bounds, cell or obstacle)");
}

}  // namespace
}  // namespace cellnet::mobile
