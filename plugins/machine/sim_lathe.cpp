// SPDX-License-Identifier: Apache-2.0
#include "sim_lathe.hpp"

#include <algorithm>
#include <cmath>

namespace cellnet::machine {
namespace {

/// A free spot on the station table for a finished part: the first cell of a 4 x 3 grid with no part
/// lying within 70 mm of its centre. False when the table is full.
bool free_spot(const sim::WorldState& s, double& x, double& y) {
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 4; ++column) {
      const double cx = (column + 0.5) * sim::table_width_mm / 4;
      const double cy = (row + 0.5) * sim::table_depth_mm / 3;
      const bool taken = std::any_of(s.parts, s.parts + s.part_count, [&](const sim::Part& p) {
        return p.state == sim::PartState::AT_STATION && std::hypot(p.x_mm - cx, p.y_mm - cy) < 70;
      });
      if (!taken) {
        x = cx;
        y = cy;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

SimLathe::SimLathe(sim::World world, LatheTimes times) : world_(std::move(world)), times_(times) {}

std::vector<std::string> SimLathe::inputs() const {
  return {"chuck_closed", "chuck_open", "part_in_chuck", "cycle_running", "cycle_done"};
}

bool SimLathe::set_output(const std::string& name, bool value) {
  if (name == "chuck_close") {
    chuck_close_ = value;
    // The jaws do not move while the spindle turns (the lathe's own interlock): step() starts them after.
    if (value == jaws_closed_) {
      jaws_due_ = -1;
    } else if (cycle_due_ < 0 && jaws_due_ < 0) {
      jaws_due_ = now_ + times_.chuck_s;
    }
    return true;
  }
  if (name == "cycle_start") {
    if (value && !cycle_start_ && cycle_due_ < 0 && jaws_due_ < 0 && jaws_closed_ && part_in_chuck_) {
      cycle_due_ = now_ + times_.cycle_s;
    }
    if (!value) cycle_done_ = false;
    cycle_start_ = value;
    return true;
  }
  return false;
}

std::optional<bool> SimLathe::input(const std::string& name) const {
  const bool resting = jaws_due_ < 0;
  if (name == "chuck_closed") return resting && jaws_closed_;
  if (name == "chuck_open") return resting && !jaws_closed_;
  if (name == "part_in_chuck") return part_in_chuck_;
  if (name == "cycle_running") return cycle_due_ >= 0;
  if (name == "cycle_done") return cycle_done_;
  return std::nullopt;
}

void SimLathe::step(double now) {
  now_ = now;
  if (cycle_due_ >= 0 && now >= cycle_due_) cycle_ended();
  if (cycle_due_ < 0 && jaws_due_ < 0 && chuck_close_ != jaws_closed_) jaws_due_ = now + times_.chuck_s;
  if (jaws_due_ >= 0 && now >= jaws_due_) chuck_moved();
}

void SimLathe::chuck_moved() {
  jaws_due_ = -1;
  if (jaws_closed_ == chuck_close_) return;
  jaws_closed_ = chuck_close_;
  if (jaws_closed_) {
    part_in_chuck_ = world_.update([](sim::WorldState& s) {
      if (s.feeder_parts == 0) return false;
      --s.feeder_parts;
      return true;
    });
    part_machined_ = false;
  } else if (part_in_chuck_) {
    const bool machined = part_machined_;
    world_.update([machined](sim::WorldState& s) {
      if (!machined) {
        ++s.feeder_parts;  // an unmachined part goes back where it came from
        return;
      }
      ++s.machined;
      double x = 0;
      double y = 0;
      if (s.part_count >= sim::max_parts || !free_spot(s, x, y)) return;  // the table is full: it stays in the tray
      sim::Part& p = s.parts[s.part_count];
      p = sim::Part{};
      p.id = s.part_count + 1;
      p.state = sim::PartState::AT_STATION;
      p.x_mm = x;
      p.y_mm = y;
      p.angle_deg = std::fmod(37.0 * s.machined, 180.0);  // parts fall out of the chuck at varied angles
      p.length_mm = 60;
      p.width_mm = 30;
      ++s.part_count;
    });
    part_in_chuck_ = false;
    part_machined_ = false;
  }
}

void SimLathe::cycle_ended() {
  cycle_due_ = -1;
  part_machined_ = true;
  cycle_done_ = cycle_start_;
}

}  // namespace cellnet::machine
