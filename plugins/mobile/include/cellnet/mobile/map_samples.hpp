// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The map a trajectory controller plans on, as bounded trace samples for whoever draws the floor (the
/// live page): its bounds, the known obstacle rectangles, and the cells the robot's sensors marked, row by row.

#include <cstddef>
#include <string>
#include <vector>

#include "cellnet/mobile/occupancy_map.hpp"

namespace cellnet::mobile {

/// One sample for the device to send: its name and values.
struct NamedSample {
  std::string name;
  std::vector<double> values;
};

/// Turns an OccupancyMap into samples, sent on change at a bounded rate and size:
/// - `map` {x0, y0, x1, y1, cell_mm, obstacles}: bounds, cell size and how many `obstacle`s follow;
/// - `obstacle` {x0, y0, x1, y1, index}: a known rectangle (at most MAX_OBSTACLES);
/// - `map_row` {row, c0, n0, c1, n1, ...}: the runs of seen cells (OccupancyMap::cell_seen) in one row, the
///   row's whole state (none: the row is clear), at most MAX_RUNS runs.
/// The whole map goes at the first pass and every KEYFRAME_S after (a viewer that joins late learns it); between,
/// only the rows that changed, at most ROWS_PER_PASS of them every CHANGE_PERIOD_S.
class MapSamples {
 public:
  static constexpr std::size_t MAX_OBSTACLES = 64;
  static constexpr std::size_t MAX_RUNS = 31;  ///< 1 + 2 * 31 values: within a sample's 64
  static constexpr std::size_t ROWS_PER_PASS = 16;
  static constexpr double CHANGE_PERIOD_S = 0.5;
  static constexpr double KEYFRAME_S = 30;

  /// The samples due at cell time `now` (seconds) for `map`; empty when nothing is due.
  std::vector<NamedSample> due(const OccupancyMap& map, double now);

  /// The `map_row` values of row `row` of `map` as it is now.
  static std::vector<double> row_runs(const OccupancyMap& map, int row);

 private:
  void keyframe(const OccupancyMap& map, std::vector<NamedSample>& out);

  bool started_ = false;
  double next_keyframe_ = 0;
  double next_change_ = 0;
  std::vector<std::vector<double>> sent_;  ///< per row: the values last sent (or queued in pending_)
  std::vector<int> pending_;               ///< rows to send, oldest first
};

}  // namespace cellnet::mobile
