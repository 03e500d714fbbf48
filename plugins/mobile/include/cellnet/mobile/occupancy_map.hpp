// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The floor as an occupancy grid: rectangular obstacles, inflation by the robot's size, and the
/// infrared range sensors' ray casting.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cellnet/mobile/geometry.hpp"

namespace cellnet::mobile {

/// An axis-aligned rectangle on the floor, mm (x0 < x1, y0 < y1).
struct Rect {
  double x0 = 0;
  double y0 = 0;
  double x1 = 0;
  double y1 = 0;
};

/// A grid over a rectangle of floor; everything outside the bounds counts as occupied (walls).
class OccupancyMap {
 public:
  /// An empty map over `bounds` with square cells of `cell_mm`.
  OccupancyMap(Rect bounds, double cell_mm);

  /// The default floor of the carrying cell: home (0, 0), station (2400, 800), depository (5200, -1500),
  /// walls around and a few obstacles between them.
  static OccupancyMap default_floor();
  /// Reads a map file: lines `bounds X0 Y0 X1 Y1`, `cell MM`, `obstacle X0 Y0 X1 Y1`, `#` comments.
  /// Returns false with `error` ("FILE:LINE: ...") when the text is wrong.
  static bool parse(const std::string& text, const std::string& file, OccupancyMap& out, std::string& error);
  /// Parses `X0,Y0,X1,Y1;X0,Y0,X1,Y1...` (map parameters and faults); false when malformed.
  static bool parse_rects(const std::string& text, std::vector<Rect>& out);

  /// Marks a rectangle occupied and keeps it among the obstacles().
  void add_obstacle(const Rect& r);
  /// Marks the cell holding a point occupied (an obstacle seen by a range sensor); a cell no obstacle covers
  /// becomes cell_seen().
  void mark(Point p);
  /// The rectangles given with add_obstacle, in order (the map file's, then any added).
  [[nodiscard]] const std::vector<Rect>& obstacles() const { return obstacles_; }
  /// Whether cell (c, r) is occupied only because mark() put an obstacle there (no rectangle covers it).
  [[nodiscard]] bool cell_seen(int c, int r) const;
  /// True when the point lies in an occupied cell or outside the bounds.
  [[nodiscard]] bool occupied(Point p) const;
  /// This map with every occupied cell grown by `radius_mm` (the robot's footprint as a point).
  [[nodiscard]] OccupancyMap inflated(double radius_mm) const;
  /// Distance from `from` along `heading` to the first occupied cell, at most `max_range_mm`.
  [[nodiscard]] double cast_ray(Point from, double heading, double max_range_mm) const;

  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] double cell_mm() const { return cell_; }
  [[nodiscard]] const Rect& bounds() const { return bounds_; }
  /// Whether cell (c, r) is occupied; out of range is occupied.
  [[nodiscard]] bool cell_occupied(int c, int r) const;
  /// The centre of cell (c, r).
  [[nodiscard]] Point cell_centre(int c, int r) const;
  /// The cell of a point (may be out of range).
  void cell_of(Point p, int& c, int& r) const;

 private:
  /// The index of cell (c, r) in cells_ (in range).
  [[nodiscard]] std::size_t at(int c, int r) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
  }
  Rect bounds_;
  double cell_;
  int cols_;
  int rows_;
  std::vector<std::uint8_t> cells_;  ///< 0 free, 1 an obstacle's, 2 seen (marked)
  std::vector<Rect> obstacles_;
};

}  // namespace cellnet::mobile
