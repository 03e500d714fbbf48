// SPDX-License-Identifier: Apache-2.0
// The map as bounded samples for the live page's floor: bounds, known obstacles, seen cells as row runs.
#include <gtest/gtest.h>

#include "cellnet/mobile/map_samples.hpp"

namespace cellnet::mobile {
namespace {

std::vector<NamedSample> named(const std::vector<NamedSample>& samples, const std::string& name) {
  std::vector<NamedSample> out;
  for (const auto& s : samples) {
    if (s.name == name) out.push_back(s);
  }
  return out;
}

/// A 2 m x 1 m floor of 50 mm cells (40 x 20) with two obstacles.
OccupancyMap two_obstacles() {
  OccupancyMap map(Rect{0, 0, 2000, 1000}, 50);
  map.add_obstacle(Rect{100, 100, 300, 400});
  map.add_obstacle(Rect{1000, 500, 1200, 900});
  return map;
}

/// Marks cells c0 .. c0 + n - 1 of row r seen.
void see(OccupancyMap& map, int r, int c0, int n) {
  for (int c = c0; c < c0 + n; ++c) map.mark(map.cell_centre(c, r));
}

TEST(MapSamples, TheFirstPassSendsTheBoundsAndEveryKnownObstacleAndNoRowWhileNothingIsSeen) {
  const OccupancyMap map = two_obstacles();
  MapSamples sut;
  const auto first = sut.due(map, 0);
  ASSERT_EQ(named(first, "map").size(), 1U);
  EXPECT_EQ(named(first, "map")[0].values, (std::vector<double>{0, 0, 2000, 1000, 50, 2}));
  const auto obstacles = named(first, "obstacle");
  ASSERT_EQ(obstacles.size(), 2U);
  EXPECT_EQ(obstacles[0].values, (std::vector<double>{100, 100, 300, 400, 0}));
  EXPECT_EQ(obstacles[1].values, (std::vector<double>{1000, 500, 1200, 900, 1}));
  EXPECT_TRUE(named(first, "map_row").empty());
  EXPECT_TRUE(sut.due(map, 0.6).empty());
}

TEST(MapSamples, ASeenCellGoesAsARunOfItsRowOnceAndAgainOnlyWhenTheRowChanges) {
  OccupancyMap map = two_obstacles();
  MapSamples sut;
  (void)sut.due(map, 0);
  see(map, 12, 5, 3);
  EXPECT_TRUE(sut.due(map, 0.2).empty()) << "at most one pass every CHANGE_PERIOD_S";
  auto rows = named(sut.due(map, 0.6), "map_row");
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].values, (std::vector<double>{12, 5, 3}));
  EXPECT_TRUE(sut.due(map, 1.2).empty());
  // A mark inside a known obstacle is no seen cell: nothing new.
  map.mark(Point{150, 150});
  EXPECT_FALSE(map.cell_seen(3, 3));
  EXPECT_TRUE(map.cell_occupied(3, 3));
  EXPECT_TRUE(sut.due(map, 1.8).empty());
  see(map, 12, 30, 1);
  rows = named(sut.due(map, 2.4), "map_row");
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].values, (std::vector<double>{12, 5, 3, 30, 1})) << "the whole row, each run once";
}

TEST(MapSamples, ManyChangedRowsGoAFewAPassAndAKeyframeSendsTheWholeMapAgain) {
  OccupancyMap map(Rect{0, 0, 2000, 2000}, 50);
  map.add_obstacle(Rect{0, 0, 100, 100});
  MapSamples sut;
  (void)sut.due(map, 0);
  for (int r = 10; r < 30; ++r) see(map, r, 20, 2);
  const auto first = named(sut.due(map, 0.6), "map_row");
  ASSERT_EQ(first.size(), MapSamples::ROWS_PER_PASS);
  EXPECT_EQ(first[0].values, (std::vector<double>{10, 20, 2}));
  const auto rest = named(sut.due(map, 1.2), "map_row");
  ASSERT_EQ(rest.size(), 20U - MapSamples::ROWS_PER_PASS);
  EXPECT_EQ(rest.back().values, (std::vector<double>{29, 20, 2}));
  EXPECT_TRUE(sut.due(map, 1.8).empty());
  // The keyframe: the map, its obstacle, and every row with seen cells again (a viewer that joined late).
  const auto keyframe = sut.due(map, MapSamples::KEYFRAME_S + 1);
  EXPECT_EQ(named(keyframe, "map").size(), 1U);
  EXPECT_EQ(named(keyframe, "obstacle").size(), 1U);
  EXPECT_EQ(named(keyframe, "map_row").size(), MapSamples::ROWS_PER_PASS);
  EXPECT_EQ(named(sut.due(map, MapSamples::KEYFRAME_S + 1.6), "map_row").size(), 20U - MapSamples::ROWS_PER_PASS);
}

TEST(MapSamples, ARowOfMoreRunsThanASampleHoldsIsCutToTheFirstRuns) {
  OccupancyMap map(Rect{0, 0, 5000, 100}, 50);  // 100 columns
  for (int c = 0; c < 100; c += 2) see(map, 1, c, 1);
  const auto runs = MapSamples::row_runs(map, 1);
  ASSERT_EQ(runs.size(), 1 + 2 * MapSamples::MAX_RUNS);
  EXPECT_EQ(runs[1], 0);
  EXPECT_EQ(runs[runs.size() - 2], 2.0 * (MapSamples::MAX_RUNS - 1));
  EXPECT_LE(runs.size(), 64U) << "a sample carries at most 64 values";
}

}  // namespace
}  // namespace cellnet::mobile
