// SPDX-License-Identifier: Apache-2.0
// The occupancy grid of the floor and the range sensors' ray casting.
#include "cellnet/mobile/occupancy_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellnet/mobile/text_lines.hpp"

namespace cellnet::mobile {

OccupancyMap::OccupancyMap(Rect bounds, double cell_mm)
    : bounds_(bounds),
      cell_(cell_mm),
      cols_(std::max(1, static_cast<int>(std::ceil((bounds.x1 - bounds.x0) / cell_mm)))),
      rows_(std::max(1, static_cast<int>(std::ceil((bounds.y1 - bounds.y0) / cell_mm)))),
      cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0) {}

OccupancyMap OccupancyMap::default_floor() {
  OccupancyMap map(Rect{-1000, -2500, 6500, 2200}, 50);
  map.add_obstacle(Rect{1000, -400, 1400, 1300});   // a machine between home and the station
  map.add_obstacle(Rect{3300, -1300, 3700, 400});   // a rack on the way to the depository
  map.add_obstacle(Rect{4300, 300, 5200, 700});     // a pallet beside the aisle
  map.add_obstacle(Rect{-1000, 1700, 600, 2200});   // a bench along the wall
  return map;
}

bool OccupancyMap::parse_rects(const std::string& text, std::vector<Rect>& out) {
  return for_each_item(text, [&](std::istringstream& fields) {
    Rect r;
    std::string rest;
    if (!(fields >> r.x0 >> r.y0 >> r.x1 >> r.y1) || (fields >> rest) || r.x1 <= r.x0 || r.y1 <= r.y0) return false;
    out.push_back(r);
    return true;
  });
}

bool OccupancyMap::parse(const std::string& text, const std::string& file, OccupancyMap& out, std::string& error) {
  Rect bounds{-1000, -2500, 6500, 2200};
  double cell = 50;
  std::vector<Rect> obstacles;
  std::istringstream in(text);
  const bool ok = for_each_line(in, file, error, [&](const std::string& key, std::istringstream& fields) -> std::string {
    std::string rest;
    if (key == "bounds" || key == "obstacle") {
      Rect r;
      if (!(fields >> r.x0 >> r.y0 >> r.x1 >> r.y1) || (fields >> rest) || r.x1 <= r.x0 || r.y1 <= r.y0) {
        return "`" + key + "` needs four numbers X0 Y0 X1 Y1 with X0 < X1 and Y0 < Y1";
      }
      (key == "bounds" ? bounds : obstacles.emplace_back()) = r;
    } else if (key == "cell") {
      if (!(fields >> cell) || (fields >> rest) || !(cell >= 10 && cell <= 500)) return "`cell` needs one size from 10 to 500 mm";
    } else {
      return "unknown key '" + key + "' (expected bounds, cell or obstacle)";
    }
    return {};
  });
  if (!ok) return false;
  out = OccupancyMap(bounds, cell);
  for (const auto& r : obstacles) out.add_obstacle(r);
  return true;
}

void OccupancyMap::cell_of(Point p, int& c, int& r) const {
  c = static_cast<int>(std::floor((p.x - bounds_.x0) / cell_));
  r = static_cast<int>(std::floor((p.y - bounds_.y0) / cell_));
}

Point OccupancyMap::cell_centre(int c, int r) const {
  return Point{bounds_.x0 + (c + 0.5) * cell_, bounds_.y0 + (r + 0.5) * cell_};
}

bool OccupancyMap::cell_occupied(int c, int r) const {
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return true;
  return cells_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)] != 0;
}

bool OccupancyMap::cell_seen(int c, int r) const {
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return false;
  return cells_[at(c, r)] == 2;
}

void OccupancyMap::add_obstacle(const Rect& rect) {
  obstacles_.push_back(rect);
  int c0 = 0;
  int r0 = 0;
  int c1 = 0;
  int r1 = 0;
  cell_of(Point{rect.x0, rect.y0}, c0, r0);
  cell_of(Point{rect.x1 - 1e-9, rect.y1 - 1e-9}, c1, r1);
  for (int r = std::max(0, r0); r <= std::min(rows_ - 1, r1); ++r) {
    for (int c = std::max(0, c0); c <= std::min(cols_ - 1, c1); ++c) {
      cells_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)] = 1;
    }
  }
}

void OccupancyMap::mark(Point p) {
  int c = 0;
  int r = 0;
  cell_of(p, c, r);
  if (c >= 0 && r >= 0 && c < cols_ && r < rows_) {
    if (cells_[at(c, r)] == 0) cells_[at(c, r)] = 2;
  }
}

bool OccupancyMap::occupied(Point p) const {
  int c = 0;
  int r = 0;
  cell_of(p, c, r);
  return cell_occupied(c, r);
}

OccupancyMap OccupancyMap::inflated(double radius_mm) const {
  OccupancyMap out(bounds_, cell_);
  const int reach = static_cast<int>(std::ceil(radius_mm / cell_));
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (!cell_occupied(c, r)) continue;
      for (int dr = -reach; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          if (std::hypot(dc, dr) * cell_ > radius_mm + cell_ * 0.5) continue;
          const int cc = c + dc;
          const int rr = r + dr;
          if (cc >= 0 && rr >= 0 && cc < cols_ && rr < rows_) {
            out.cells_[static_cast<std::size_t>(rr) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(cc)] = 1;
          }
        }
      }
    }
  }
  // The walls (outside the bounds) grow inwards too.
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const Point p = cell_centre(c, r);
      const double edge = std::min({p.x - bounds_.x0, bounds_.x1 - p.x, p.y - bounds_.y0, bounds_.y1 - p.y});
      if (edge < radius_mm) {
        out.cells_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)] = 1;
      }
    }
  }
  return out;
}

double OccupancyMap::cast_ray(Point from, double heading, double max_range_mm) const {
  const double step = cell_ / 4;
  const double dx = std::cos(heading);
  const double dy = std::sin(heading);
  for (double d = 0; d < max_range_mm; d += step) {
    if (occupied(Point{from.x + dx * d, from.y + dy * d})) return d;
  }
  return max_range_mm;
}

}  // namespace cellnet::mobile
