// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The gripper of the paper's arm robot (section 4.2): two parallel fingers with proximity LED arrays
/// and a slippage sensor. One model, driven by the `hand` device and by the `arm` device's OPEN, CLOSE,
/// GRASP and RELEASE statements alike.

#include <array>
#include <cstddef>
#include <string>

namespace cellnet::hand {

/// The hand's build and its servo rates.
struct HandParams {
  double max_opening_mm = 80;       ///< fingers fully open
  double finger_speed_mm_s = 120;   ///< opening/closing speed
  double force_rate_n_s = 40;       ///< how fast GRASP raises the grip force
  double max_force_n = 40;          ///< the finger drive's limit
  double friction = 0.5;            ///< finger pad on a part (Coulomb)
  double force_margin = 1.25;       ///< GRASP stops raising force at this multiple of what holds the part
  double release_slip = 0.5;        ///< RELEASE opens when the slippage signal falls below -release_slip
  double led_pitch_mm = 6;          ///< spacing of the LEDs along a finger
  double led_range_mm = 60;         ///< farthest distance an LED sees
  double contact_stiffness_n_mm = 2;///< a held part pressed onto a surface below
};

/// LEDs per finger.
inline constexpr std::size_t leds_per_finger = 8;

/// The object between the fingers as the simulation knows it, in the tool frame (x along the fingers'
/// planes, y the closing direction, z up; mm and degrees).
struct GraspObject {
  bool present = false;
  double x_mm = 0;          ///< centre
  double y_mm = 0;
  double angle_deg = 0;     ///< the object's long edge from the tool's x axis
  double length_mm = 0;
  double width_mm = 0;
  double mass_kg = 0.2;
  double friction_scale = 1;///< 1 for a clean part; below 1 for an oily one (the slip fault)
  double support_n = 0;     ///< force of a surface below pushing the object up
};

/// What the proximity arrays see: per LED the distance from its finger's plane to the object (or -1),
/// and the estimate a grasp uses: mean gap per finger and the object's edge angle to the finger planes.
struct Proximity {
  std::array<double, leds_per_finger> left{};   ///< finger at +y, looking towards -y
  std::array<double, leds_per_finger> right{};  ///< finger at -y, looking towards +y
  bool seen = false;          ///< both fingers see the object
  double offset_mm = 0;       ///< object centre offset from the fingers' midplane, +y
  double angle_deg = 0;       ///< the facing edge's angle to the fingers' planes
};

/// What the hand is doing.
enum class HandActivity { IDLE, OPENING, CLOSING, GRASPING, RELEASING };

/// Simulated hand: finger opening, grip force, slippage, proximity. Not thread-safe; one owner steps it.
class HandModel {
 public:
  explicit HandModel(HandParams params = {}) : params_(params), opening_mm_(params.max_opening_mm) {}

  /// Starts opening the fingers fully (drops what they hold).
  void open();
  /// Starts closing the fingers with a light force (whatever is between them is clamped, not tested).
  void close();
  /// Starts a grasp: close to contact, then raise the force up to `max_force_n` until nothing slips.
  void grasp(double max_force_n);
  /// Arms release on contact: the hand opens when a surface below takes the held object's weight.
  void arm_release();

  /// Advances by `dt` s with the object between the fingers and the hand's vertical acceleration.
  void step(double dt, const GraspObject& object, double up_acceleration_mm_s2 = 0);

  /// The proximity arrays' view of `object` at the current opening.
  [[nodiscard]] Proximity sense(const GraspObject& object) const;

  /// What the hand is doing now.
  [[nodiscard]] HandActivity activity() const { return activity_; }
  /// True when the current activity has ended.
  [[nodiscard]] bool settled() const { return activity_ == HandActivity::IDLE; }
  /// Why the last activity failed ("" when it did not).
  [[nodiscard]] const std::string& failure() const { return failure_; }
  /// True while the fingers hold an object.
  [[nodiscard]] bool holding() const { return holding_; }
  /// Distance between the fingers.
  [[nodiscard]] double opening_mm() const { return opening_mm_; }
  /// Grip force.
  [[nodiscard]] double force_n() const { return force_n_; }
  /// The slippage signal, in weights of the object: > 0 it slides out of the fingers, < 0 it is pushed
  /// up into them (contact below), 0 held still.
  [[nodiscard]] double slip() const { return slip_; }
  /// True once a held object has slid out of the fingers (cleared by the next grasp).
  [[nodiscard]] bool dropped() const { return dropped_; }
  /// Forgets a held object without opening (it was taken away).
  void let_go() { holding_ = false; }
  /// The hand's build.
  [[nodiscard]] const HandParams& params() const { return params_; }

 private:
  /// The object's width across the fingers (the closing direction) at its angle.
  static double extent_across(const GraspObject& object);
  void finish(const std::string& failure = {});

  HandParams params_;
  HandActivity activity_ = HandActivity::IDLE;
  double opening_mm_;
  double force_n_ = 0;
  double force_limit_n_ = 0;
  double slip_ = 0;
  double slid_mm_ = 0;
  bool holding_ = false;
  bool dropped_ = false;
  bool release_armed_ = false;
  std::string failure_;
};

}  // namespace cellnet::hand
