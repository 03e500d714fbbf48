// SPDX-License-Identifier: Apache-2.0
// The map as bounded samples: a whole keyframe now and then, changed rows between.
#include "cellnet/mobile/map_samples.hpp"

#include <algorithm>

namespace cellnet::mobile {

std::vector<double> MapSamples::row_runs(const OccupancyMap& map, int row) {
  std::vector<double> out{static_cast<double>(row)};
  for (int c = 0; c < map.cols() && out.size() < 1 + 2 * MAX_RUNS;) {
    if (!map.cell_seen(c, row)) {
      ++c;
      continue;
    }
    const int start = c;
    while (c < map.cols() && map.cell_seen(c, row)) ++c;
    out.push_back(start);
    out.push_back(c - start);
  }
  return out;
}

void MapSamples::keyframe(const OccupancyMap& map, std::vector<NamedSample>& out) {
  const Rect& b = map.bounds();
  const auto& rects = map.obstacles();
  const std::size_t shown = std::min(rects.size(), MAX_OBSTACLES);
  out.push_back({"map", {b.x0, b.y0, b.x1, b.y1, map.cell_mm(), static_cast<double>(shown)}});
  for (std::size_t i = 0; i < shown; ++i) {
    out.push_back({"obstacle", {rects[i].x0, rects[i].y0, rects[i].x1, rects[i].y1, static_cast<double>(i)}});
  }
  // Every row that has seen cells goes again, through the bounded passes.
  sent_.resize(static_cast<std::size_t>(map.rows()));
  for (int r = 0; r < map.rows(); ++r) {
    if (row_runs(map, r).size() > 1 && std::find(pending_.begin(), pending_.end(), r) == pending_.end()) {
      pending_.push_back(r);
    }
  }
}

std::vector<NamedSample> MapSamples::due(const OccupancyMap& map, double now) {
  std::vector<NamedSample> out;
  if (!started_ || now >= next_keyframe_) {
    keyframe(map, out);
    started_ = true;
    next_keyframe_ = now + KEYFRAME_S;
  }
  if (now < next_change_) return out;
  next_change_ = now + CHANGE_PERIOD_S;
  sent_.resize(static_cast<std::size_t>(map.rows()));
  for (int r = 0; r < map.rows(); ++r) {
    auto runs = row_runs(map, r);
    auto& sent = sent_[static_cast<std::size_t>(r)];
    if (sent.empty()) sent = {static_cast<double>(r)};  // a row never sent is clear to the viewer
    if (runs == sent) continue;
    sent = std::move(runs);
    if (std::find(pending_.begin(), pending_.end(), r) == pending_.end()) pending_.push_back(r);
  }
  const std::size_t now_sent = std::min(pending_.size(), ROWS_PER_PASS);
  for (std::size_t i = 0; i < now_sent; ++i) out.push_back({"map_row", row_runs(map, pending_[i])});
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(now_sent));
  return out;
}

}  // namespace cellnet::mobile
