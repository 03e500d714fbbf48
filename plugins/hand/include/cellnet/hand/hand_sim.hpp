// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The hand's simulation backend: the HandModel acting on the simulated world's parts (C1), through
/// the hand's record in the world (where the arm put the fingers, what is below them).

#include <cstdint>
#include <span>
#include <string>

#include "cellnet/hand/hand_model.hpp"
#include "cellnet/plugin/device.hpp"
#include "cellnet/sim/world.hpp"

namespace cellnet::hand {

/// The declarations of the hand's parameters (`hand.max_force`, `hand.friction`, ...).
std::span<const plugin::ParamSpec> hand_parameters();

/// The hand's parameters from values read against hand_parameters().
HandParams read_hand_params(const plugin::ParamValues& values);

/// What a step of the simulated hand did to the world.
struct HandEvents {
  std::uint32_t taken = 0;     ///< part id the grasp took
  std::uint32_t dropped = 0;   ///< part id that slipped out of the fingers
  std::uint32_t placed = 0;    ///< part id released onto the mobile robot's tray
};

/// The hand model plus the world it grips in. One per device; step it only while a command drives it.
class HandSim {
 public:
  /// `slip_part`: the part id that slips during transport (the fault scenario), 0 for none.
  HandSim(HandParams params, std::uint32_t slip_part) : model_(params), slip_part_(slip_part) {}

  /// Starts a grasp with at most `max_force_n` (the world's part between the fingers, if any).
  void grasp(double max_force_n) { model_.grasp(max_force_n); }
  /// Starts closing lightly.
  void close() { model_.close(); }
  /// Opens; refused ("" when accepted) while holding a part that does not rest on the mobile robot's tray.
  std::string open(const sim::WorldState& world);
  /// Arms release on contact; refused when the surface below the hand is not the tray.
  std::string arm_release(const sim::WorldState& world);

  /// Advances the hand by `dt` s in `world` (under the world's lock): finds the object between the
  /// fingers, steps the model, moves parts between AT_STATION, IN_HAND, ON_MOBILE and DROPPED.
  HandEvents step(double dt, sim::WorldState& world);

  /// The object between the fingers in the tool frame, as the simulation sees it.
  [[nodiscard]] GraspObject object_between_fingers(const sim::WorldState& world) const;
  /// The hand model this backend steps.
  [[nodiscard]] const HandModel& model() const { return model_; }

 private:
  HandModel model_;
  std::uint32_t slip_part_ = 0;
  std::uint32_t my_part_ = 0;  // the part this model took: another device's hand model may drive the fingers
  double grasp_x_mm_ = 0;  // where the grasp closed, for "carried away in transport"
  double grasp_y_mm_ = 0;
};

}  // namespace cellnet::hand
