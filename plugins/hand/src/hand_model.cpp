// SPDX-License-Identifier: Apache-2.0
// The hand's physics: finger travel, Coulomb friction against the object's weight and the arm's
// acceleration, a slippage sensor, and LED proximity arrays seen as rays against a rectangle.
#include "cellnet/hand/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace cellnet::hand {

namespace {
constexpr double G = 9.81;               // m/s^2
constexpr double LIGHT_CLAMP_N = 5;      // CLOSE without a grasp's force search
constexpr double SLIDE_MM_S = 150;       // how fast an object slides out per weight of missing friction
constexpr double SLID_OUT_MM = 10;       // slid this far, the object has left the fingers
constexpr double DEG = M_PI / 180.0;

// Distance along the ray from `origin` in direction `dir` to the rectangle; -1 when missed.
double ray_to_rectangle(double ox, double oy, double dx, double dy, const GraspObject& o) {
  const double c = std::cos(-o.angle_deg * DEG);
  const double s = std::sin(-o.angle_deg * DEG);
  const double px = c * (ox - o.x_mm) - s * (oy - o.y_mm);
  const double py = s * (ox - o.x_mm) + c * (oy - o.y_mm);
  const double ux = c * dx - s * dy;
  const double uy = s * dx + c * dy;
  double t_near = -1e18;
  double t_far = 1e18;
  for (auto [p, u, half] : {std::tuple<double, double, double>{px, ux, o.length_mm / 2},
                            std::tuple<double, double, double>{py, uy, o.width_mm / 2}}) {
    if (std::abs(u) < 1e-12) {
      if (std::abs(p) > half) return -1;
      continue;
    }
    double t1 = (-half - p) / u;
    double t2 = (half - p) / u;
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_far < 0) return -1;
  return std::max(0.0, t_near);
}

// Least-squares slope of distance over LED position, over the LEDs that see something.
bool fit(const std::array<double, leds_per_finger>& d, double pitch, double& mean, double& slope) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] < 0) continue;
    const double x = (static_cast<double>(i) - (leds_per_finger - 1) / 2.0) * pitch;
    n += 1;
    sx += x;
    sy += d[i];
    sxx += x * x;
    sxy += x * d[i];
  }
  if (n < 2 || n * sxx - sx * sx < 1e-9) return false;
  slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  mean = (sy - slope * sx) / n;  // the distance at the array's middle
  return true;
}

}  // namespace

void HandModel::open() {
  activity_ = HandActivity::OPENING;
  holding_ = false;
  release_armed_ = false;
  force_n_ = 0;
  failure_.clear();
}

void HandModel::close() {
  if (holding_) return;  // already closed on something
  activity_ = HandActivity::CLOSING;
  force_limit_n_ = LIGHT_CLAMP_N;
  failure_.clear();
}

void HandModel::grasp(double max_force_n) {
  activity_ = HandActivity::GRASPING;
  force_limit_n_ = std::min(max_force_n, params_.max_force_n);
  force_n_ = 0;
  holding_ = false;
  dropped_ = false;
  slid_mm_ = 0;
  failure_.clear();
}

void HandModel::arm_release() {
  release_armed_ = true;
  activity_ = HandActivity::RELEASING;
  failure_.clear();
}

void HandModel::finish(const std::string& failure) {
  activity_ = HandActivity::IDLE;
  failure_ = failure;
}

double HandModel::extent_across(const GraspObject& o) {
  const double a = o.angle_deg * DEG;
  return o.length_mm * std::abs(std::sin(a)) + o.width_mm * std::abs(std::cos(a));
}

void HandModel::step(double dt, const GraspObject& object, double up_acceleration_mm_s2) {
  const double weight = object.mass_kg * G;
  const double capacity = 2 * params_.friction * object.friction_scale * force_n_;
  switch (activity_) {
    case HandActivity::OPENING:
      opening_mm_ = std::min(params_.max_opening_mm, opening_mm_ + params_.finger_speed_mm_s * dt);
      if (opening_mm_ >= params_.max_opening_mm) finish();
      break;
    case HandActivity::CLOSING:
    case HandActivity::GRASPING: {
      // The fingers centre the object as they close: the first to touch pushes it to the midplane.
      const double contact = object.present ? extent_across(object) + 2 * std::abs(object.y_mm) : -1;
      if (!holding_ && force_n_ == 0) {
        opening_mm_ = std::max(0.0, opening_mm_ - params_.finger_speed_mm_s * dt);
        if (object.present && opening_mm_ <= contact) {
          opening_mm_ = extent_across(object);
          force_n_ = activity_ == HandActivity::CLOSING ? LIGHT_CLAMP_N : 0.5;
          if (activity_ == HandActivity::CLOSING) {
            holding_ = true;
            finish();
          }
        } else if (opening_mm_ <= 0) {
          finish(activity_ == HandActivity::GRASPING ? "nothing between the fingers: they closed empty" : "");
        }
        break;
      }
      // In contact: the slippage sensor feels the object's weight pulling through the pads (the grasp
      // lifts it off its support by a hair), and the force rises until friction holds it with margin.
      slip_ = std::max(0.0, weight - capacity) / weight;
      if (capacity >= params_.force_margin * weight) {
        slip_ = 0;
        holding_ = true;
        finish();
      } else if (force_n_ >= force_limit_n_) {
        force_n_ = 0;
        finish("the part slips even at the grip force limit of " + std::to_string(force_limit_n_) + " N");
      } else {
        force_n_ = std::min(force_limit_n_, force_n_ + params_.force_rate_n_s * dt);
      }
      break;
    }
    case HandActivity::IDLE:
    case HandActivity::RELEASING:
      break;
  }
  if (!holding_ || activity_ == HandActivity::GRASPING) {
    if (!holding_ && activity_ != HandActivity::GRASPING) slip_ = 0;
    return;
  }
  // Held: the pads carry weight plus inertia minus what a surface below takes.
  const double load = object.mass_kg * (G + up_acceleration_mm_s2 / 1000.0) - object.support_n;
  if (object.support_n > 0) {
    slip_ = -object.support_n / weight;  // the object is pushed up into the fingers: the signal rises inversely
  } else if (load > capacity) {
    slip_ = (load - capacity) / weight;
    slid_mm_ += slip_ * SLIDE_MM_S * dt;
    if (slid_mm_ >= SLID_OUT_MM) {
      holding_ = false;
      dropped_ = true;
      force_n_ = 0;
    }
  } else {
    slip_ = 0;
  }
  if (release_armed_ && slip_ < -params_.release_slip) {
    open();
  }
}

Proximity HandModel::sense(const GraspObject& object) const {
  Proximity out;
  out.left.fill(-1);
  out.right.fill(-1);
  if (object.present) {
    for (std::size_t i = 0; i < leds_per_finger; ++i) {
      const double x = (static_cast<double>(i) - (leds_per_finger - 1) / 2.0) * params_.led_pitch_mm;
      const double l = ray_to_rectangle(x, opening_mm_ / 2, 0, -1, object);
      const double r = ray_to_rectangle(x, -opening_mm_ / 2, 0, 1, object);
      out.left[i] = l >= 0 && l <= params_.led_range_mm ? l : -1;
      out.right[i] = r >= 0 && r <= params_.led_range_mm ? r : -1;
    }
  }
  double gl = 0, sl = 0, gr = 0, sr = 0;
  if (fit(out.left, params_.led_pitch_mm, gl, sl) && fit(out.right, params_.led_pitch_mm, gr, sr)) {
    out.seen = true;
    out.offset_mm = (gr - gl) / 2;
    // The left face runs at y = opening/2 - d(x), the right at -opening/2 + d(x).
    out.angle_deg = (std::atan(-sl) + std::atan(sr)) / 2 / DEG;
  }
  return out;
}

}  // namespace cellnet::hand
