// SPDX-License-Identifier: Apache-2.0
// The simulated hand in the simulated world: which part is between the fingers, what holds it, and
// where it goes when the fingers open or it slips out.
#include "cellnet/hand/hand_sim.hpp"

#include <cmath>

namespace cellnet::hand {

namespace {
constexpr double DEG = M_PI / 180.0;
constexpr double FINGER_HALF_LENGTH_MM = 24;  // the pads (and the LED arrays) along the fingers
constexpr double TRANSPORT_MM = 50;           // carried this far from where it was grasped, the part is in transport
constexpr double OILY_FRICTION = 0.05;        // the slip fault: the part's surface is oily
constexpr double RESTING_MM = 2;              // a part this close to the tray rests on it

sim::Part* find_part(sim::WorldState& world, std::uint32_t id) {
  for (std::uint32_t i = 0; i < world.part_count; ++i) {
    if (world.parts[i].id == id) return &world.parts[i];
  }
  return nullptr;
}
}  // namespace

std::span<const plugin::ParamSpec> hand_parameters() {
  using plugin::ParamType;
  static const plugin::ParamSpec table[] = {
      {.name = "hand.max_force", .type = ParamType::NUMBER, .default_value = "40",
       .help = "N, the finger drive's limit (and GRASP's force when a command gives none)", .min = 1, .max = 500},
      {.name = "hand.friction", .type = ParamType::NUMBER, .default_value = "0.5",
       .help = "finger pad on a part (Coulomb)", .min = 0.01, .max = 2},
      {.name = "hand.max_opening", .type = ParamType::NUMBER, .default_value = "80", .help = "mm, fingers fully open",
       .min = 10, .max = 300},
      {.name = "hand.finger_speed", .type = ParamType::NUMBER, .default_value = "120",
       .help = "mm/s, opening and closing speed", .min = 1, .max = 1000},
      {.name = "hand.force_rate", .type = ParamType::NUMBER, .default_value = "40",
       .help = "N/s, how fast GRASP raises the grip force", .min = 0.1, .max = 1000},
  };
  return table;
}

HandParams read_hand_params(const plugin::ParamValues& values) {
  HandParams out;
  out.max_force_n = values.number("hand.max_force");
  out.friction = values.number("hand.friction");
  out.max_opening_mm = values.number("hand.max_opening");
  out.finger_speed_mm_s = values.number("hand.finger_speed");
  out.force_rate_n_s = values.number("hand.force_rate");
  return out;
}

GraspObject HandSim::object_between_fingers(const sim::WorldState& world) const {
  GraspObject best;
  const auto& hand = world.hand;
  if (!hand.tool_known) return best;
  double best_distance = 1e18;
  for (std::uint32_t i = 0; i < world.part_count; ++i) {
    const sim::Part& p = world.parts[i];
    const bool held = p.state == sim::PartState::IN_HAND && p.id == hand.held_part;
    if (!held && p.state != sim::PartState::AT_STATION) continue;
    GraspObject o;
    o.present = true;
    o.length_mm = p.length_mm;
    o.width_mm = p.width_mm;
    const bool in_transport = std::hypot(hand.tool_x_mm - grasp_x_mm_, hand.tool_y_mm - grasp_y_mm_) > TRANSPORT_MM;
    o.friction_scale = held && p.id == slip_part_ && in_transport ? OILY_FRICTION : 1;
    if (held) {
      o.support_n = model_.params().contact_stiffness_n_mm *
                    std::max(0.0, hand.grip_offset_mm - hand.surface_below_mm);
      return o;  // centred between the fingers since the grasp
    }
    // A part on the table is between the fingers when the fingertips are below its top and it lies
    // within the pads' reach; in the tool frame (rotated by the wrist's yaw).
    if (hand.tool_z_mm >= sim::part_height_mm || hand.tool_z_mm < -2) continue;
    const double dx = p.x_mm - hand.tool_x_mm;
    const double dy = p.y_mm - hand.tool_y_mm;
    const double c = std::cos(hand.tool_yaw_deg * DEG);
    const double s = std::sin(hand.tool_yaw_deg * DEG);
    o.x_mm = c * dx + s * dy;
    o.y_mm = -s * dx + c * dy;
    o.angle_deg = p.angle_deg - hand.tool_yaw_deg;
    if (std::abs(o.x_mm) > FINGER_HALF_LENGTH_MM || std::abs(o.y_mm) > model_.params().max_opening_mm / 2) continue;
    const double d = std::hypot(o.x_mm, o.y_mm);
    if (d < best_distance) {
      best_distance = d;
      best = o;
    }
  }
  return best;
}

std::string HandSim::open(const sim::WorldState& world) {
  const auto& hand = world.hand;
  if (model_.holding() && hand.held_part != 0 &&
      !(hand.surface_kind == 2 && hand.grip_offset_mm - hand.surface_below_mm > -RESTING_MM)) {
    return "refusing to open: part " + std::to_string(hand.held_part) +
           " would fall (the hand releases only onto the mobile robot's tray, with the part resting on it)";
  }
  model_.open();
  return {};
}

std::string HandSim::arm_release(const sim::WorldState& world) {
  if (!model_.holding() || world.hand.held_part == 0) return "RELEASE needs a part in the hand";
  if (world.hand.surface_kind != 2) return "refusing to release: no mobile robot tray below the hand";
  model_.arm_release();
  return {};
}

HandEvents HandSim::step(double dt, sim::WorldState& world) {
  HandEvents events;
  auto& hand = world.hand;
  const bool was_holding = model_.holding();
  const GraspObject object = object_between_fingers(world);
  model_.step(dt, object, hand.up_acceleration_mm_s2);
  if (!was_holding && model_.holding() && hand.held_part == 0) {
    // The grasp closed on the nearest part: find which one it was.
    double best = 1e18;
    for (std::uint32_t i = 0; i < world.part_count; ++i) {
      const sim::Part& p = world.parts[i];
      if (p.state != sim::PartState::AT_STATION) continue;
      const double d = std::hypot(p.x_mm - hand.tool_x_mm, p.y_mm - hand.tool_y_mm);
      if (d < best) {
        best = d;
        hand.held_part = p.id;
      }
    }
    if (sim::Part* p = find_part(world, hand.held_part)) {
      my_part_ = p->id;
      p->state = sim::PartState::IN_HAND;
      hand.grip_offset_mm = std::max(0.0, hand.tool_z_mm);
      grasp_x_mm_ = hand.tool_x_mm;
      grasp_y_mm_ = hand.tool_y_mm;
      events.taken = p->id;
    }
  }
  if (my_part_ != 0 && hand.held_part == my_part_ && !model_.holding()) {
    sim::Part* p = find_part(world, hand.held_part);
    if (p != nullptr && model_.dropped()) {
      p->state = sim::PartState::DROPPED;
      ++world.dropped;
      events.dropped = p->id;
    } else if (p != nullptr) {
      p->state = sim::PartState::ON_MOBILE;  // open() and arm_release() only let go onto the tray
      events.placed = p->id;
    }
    hand.held_part = 0;
    my_part_ = 0;
  }
  if (my_part_ == 0 && model_.settled()) return events;  // idle: the fingers may be another model's
  if (sim::Part* p = find_part(world, hand.held_part); p != nullptr && hand.held_part != 0) {
    p->x_mm = hand.tool_x_mm;
    p->y_mm = hand.tool_y_mm;
  }
  hand.opening_mm = model_.opening_mm();
  hand.force_n = model_.force_n();
  hand.slip = model_.slip();
  return events;
}

}  // namespace cellnet::hand
