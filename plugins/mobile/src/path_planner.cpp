// SPDX-License-Identifier: Apache-2.0
// A* over the inflated grid and string pulling into subgoals.
#include "cellnet/mobile/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace cellnet::mobile {
namespace {

// Crossing the soft margin is allowed but expensive, so paths keep their distance where they can.
constexpr double SOFT_CELL_PENALTY = 20;

}  // namespace

PathPlanner::PathPlanner(const OccupancyMap& known, PlannerClearance clearance)
    : hard_(known.inflated(clearance.hard_mm)), soft_(known.inflated(clearance.soft_mm)) {}

bool PathPlanner::leg_clear(Point a, Point b) const {
  const double length = distance(a, b);
  const double step = hard_.cell_mm() / 4;
  const int samples = std::max(1, static_cast<int>(std::ceil(length / step)));
  bool left_start = !hard_.occupied(a);
  for (int i = 0; i <= samples; ++i) {
    const double f = static_cast<double>(i) / samples;
    const bool blocked = hard_.occupied(Point{a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f});
    // A leg may start inside the hard margin (the robot stopped close to an obstacle) only to leave it.
    if (blocked && left_start) return false;
    if (!blocked) left_start = true;
  }
  return true;
}

std::vector<Point> PathPlanner::plan(Point start, Point goal) const {
  const int cols = hard_.cols();
  const int rows = hard_.rows();
  int sc = 0;
  int sr = 0;
  int gc = 0;
  int gr = 0;
  hard_.cell_of(start, sc, sr);
  hard_.cell_of(goal, gc, gr);
  if (sc < 0 || sr < 0 || sc >= cols || sr >= rows || hard_.cell_occupied(gc, gr)) return {};
  const auto index = [cols](int c, int r) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c); };
  const std::size_t n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(n, -1);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto heuristic = [&](int c, int r) { return std::hypot(c - gc, r - gr); };
  cost[index(sc, sr)] = 0;
  open.emplace(heuristic(sc, sr), index(sc, sr));
  bool found = false;
  while (!open.empty()) {
    const auto [f, at] = open.top();
    open.pop();
    const int c = static_cast<int>(at % static_cast<std::size_t>(cols));
    const int r = static_cast<int>(at / static_cast<std::size_t>(cols));
    if (f > cost[at] + heuristic(c, r) + 1e-9) continue;
    if (c == gc && r == gr) {
      found = true;
      break;
    }
    // The start cell may lie in the hard margin (the robot stopped close to an obstacle): it may leave it.
    const bool escaping = hard_.cell_occupied(c, r);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dc == 0 && dr == 0) continue;
        const int nc = c + dc;
        const int nr = r + dr;
        if (nc < 0 || nr < 0 || nc >= cols || nr >= rows) continue;
        if (hard_.cell_occupied(nc, nr) && !escaping) continue;
        const double step = std::hypot(dc, dr) * (soft_.cell_occupied(nc, nr) ? SOFT_CELL_PENALTY : 1.0);
        const std::size_t next = index(nc, nr);
        if (cost[at] + step < cost[next]) {
          cost[next] = cost[at] + step;
          parent[next] = static_cast<std::int64_t>(at);
          open.emplace(cost[next] + heuristic(nc, nr), next);
        }
      }
    }
  }
  if (!found) return {};
  std::vector<Point> cells;
  for (std::int64_t at = static_cast<std::int64_t>(index(gc, gr)); at >= 0; at = parent[static_cast<std::size_t>(at)]) {
    const auto u = static_cast<std::size_t>(at);
    cells.push_back(hard_.cell_centre(static_cast<int>(u % static_cast<std::size_t>(cols)),
                                      static_cast<int>(u / static_cast<std::size_t>(cols))));
  }
  std::reverse(cells.begin(), cells.end());
  cells.front() = start;
  cells.back() = goal;
  // String pulling: from each corner, along the path as far as a straight leg stays clear. The soft margin
  // has kept the path away from obstacles; a leg may cut into it, down to the hard clearance.
  std::vector<Point> subgoals;
  std::size_t from = 0;
  while (from + 1 < cells.size()) {
    std::size_t to = from + 1;
    while (to + 1 < cells.size() && leg_clear(cells[from], cells[to + 1])) ++to;
    subgoals.push_back(cells[to]);
    from = to;
  }
  return subgoals;
}

}  // namespace cellnet::mobile
