// SPDX-License-Identifier: Apache-2.0
// Time laws and paths of the three kinds of segment.
#include "cellnet/arm/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cellnet::arm {

namespace {
constexpr double RAD_TO_DEG = 180.0 / M_PI;

Eigen::Vector3d xyz(const AxisVector& v) { return {v[0], v[1], v[2]}; }

// The fastest speed along a path with unit tangent `dir` (and `yaw_per_mm` degrees of wrist per mm) that
// keeps every axis within `pick(limit)`.
template <typename Pick>
double path_limit(const Eigen::Vector3d& dir, double yaw_per_mm, const ArmLimits& limits, Pick pick) {
  double v = 1e18;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dir[i]) > 1e-9) v = std::min(v, pick(limits.axes[i]) / std::abs(dir[i]));
  }
  if (std::abs(yaw_per_mm) > 1e-12) v = std::min(v, pick(limits.axes[3]) / std::abs(yaw_per_mm));
  return v;
}
}  // namespace

// The law's phases: accelerate to `peak`, cruise, brake to the end velocity.
namespace {
struct Phases {
  double peak = 0, t_up = 0, t_cruise = 0, t_down = 0, end = 0;
};
Phases phases(const Profile& p) {
  Phases out;
  const double a = p.acceleration;
  out.end = std::min(p.end_velocity, p.velocity);
  if (out.end * out.end / (2 * a) >= p.distance) {
    // Too short to reach the corner speed: accelerate all the way.
    out.peak = std::sqrt(2 * a * p.distance);
    out.end = out.peak;
    out.t_up = out.peak / a;
    return out;
  }
  out.peak = std::min(p.velocity, std::sqrt(a * p.distance + out.end * out.end / 2));
  out.t_up = out.peak / a;
  out.t_down = (out.peak - out.end) / a;
  const double ramps = out.peak * out.peak / (2 * a) + (out.peak * out.peak - out.end * out.end) / (2 * a);
  out.t_cruise = std::max(0.0, (p.distance - ramps) / out.peak);
  return out;
}
}  // namespace

double Profile::duration() const {
  if (distance <= 0) return 0;
  const Phases f = phases(*this);
  return f.t_up + f.t_cruise + f.t_down;
}

void Profile::at(double t, double& s, double& v) const {
  if (distance <= 0) {
    s = std::max(0.0, distance);
    v = 0;
    return;
  }
  const Phases f = phases(*this);
  t = std::max(0.0, t);
  if (t >= f.t_up + f.t_cruise + f.t_down) {
    s = distance;
    v = 0;  // past the end the set-point rests there
  } else if (t < f.t_up) {
    v = acceleration * t;
    s = 0.5 * acceleration * t * t;
  } else if (t < f.t_up + f.t_cruise) {
    v = f.peak;
    s = f.peak * f.peak / (2 * acceleration) + f.peak * (t - f.t_up);
  } else {
    const double left = f.t_up + f.t_cruise + f.t_down - t;  // time to the end
    v = f.end + acceleration * left;
    s = distance - (f.end * left + 0.5 * acceleration * left * left);
  }
}

Segment Segment::point_to_point(const AxisVector& start, const AxisVector& end, const ArmLimits& limits,
                                double speed) {
  Segment s;
  s.kind_ = PathKind::POINT_TO_POINT;
  s.start_ = start;
  s.end_ = end;
  for (std::size_t i = 0; i < axis_count; ++i) {
    s.axis_profiles_[i] = Profile{std::abs(end[i] - start[i]), speed * planned_velocity_share * limits.axes[i].max_velocity,
                                  planned_acceleration_share * limits.axes[i].max_acceleration};
    s.duration_ = std::max(s.duration_, s.axis_profiles_[i].duration());
  }
  return s;
}

Segment Segment::joint_interpolated(const JointSpace& space, const JointVector& from, const JointVector& to,
                                    double near_yaw, double speed) {
  Segment s;
  s.kind_ = PathKind::JOINT;
  s.space_ = &space;
  s.joint_from_ = from;
  s.joint_to_ = to;
  // One time law for the fraction of the way: a joint's rate is its distance times the fraction's, so the
  // fraction's limits are the tightest joint's and every joint starts, brakes and ends with the others.
  double velocity = 1e18;
  double acceleration = 1e18;
  bool moves = false;
  for (std::size_t i = 0; i < joint_count; ++i) {
    const double distance = std::abs(to[i] - from[i]);
    if (distance < 1e-9) continue;
    moves = true;
    const DhJoint& limit = space.joint_limits()[i];
    velocity = std::min(velocity, speed * planned_velocity_share * limit.max_velocity / distance);
    acceleration = std::min(acceleration, planned_acceleration_share * limit.max_acceleration / distance);
  }
  s.path_profile_ = moves ? Profile{1.0, velocity, acceleration} : Profile{0.0, 1.0, 1.0};
  // The wrist's yaw, followed along the path so that a turn of more than half a revolution keeps counting.
  s.yaw_hints_.resize(yaw_hint_count);
  double yaw = near_yaw;
  for (std::size_t k = 0; k < yaw_hint_count; ++k) {
    yaw = space.axes_at(s.joints_of(static_cast<double>(k) / (yaw_hint_count - 1)), yaw)[3];
    s.yaw_hints_[k] = yaw;
  }
  s.start_ = space.axes_at(from, s.yaw_hints_.front());
  s.end_ = space.axes_at(to, s.yaw_hints_.back());
  s.duration_ = s.path_profile_.duration();
  return s;
}

JointVector Segment::joints_of(double fraction) const {
  JointVector q{};
  for (std::size_t i = 0; i < joint_count; ++i) q[i] = joint_from_[i] + fraction * (joint_to_[i] - joint_from_[i]);
  return q;
}

JointVector Segment::joints_at(double t) const {
  if (kind_ != PathKind::JOINT) return {};
  double fraction = 0, rate = 0;
  path_profile_.at(t, fraction, rate);
  return joints_of(path_profile_.distance > 0 ? fraction : 1.0);
}

Segment Segment::straight(const AxisVector& start, const AxisVector& end, const ArmLimits& limits, double speed) {
  Segment s;
  s.kind_ = PathKind::STRAIGHT;
  s.start_ = start;
  s.end_ = end;
  const Eigen::Vector3d delta = xyz(end) - xyz(start);
  const double length = delta.norm();
  const double yaw = end[3] - start[3];
  if (length < 1e-6) {
    // A turn of the wrist alone: the path coordinate is the yaw.
    s.path_profile_ = Profile{std::abs(yaw), speed * planned_velocity_share * limits.axes[3].max_velocity,
                              planned_acceleration_share * limits.axes[3].max_acceleration};
  } else {
    s.direction_ = delta / length;
    const double yaw_per_mm = yaw / length;
    s.path_profile_ = Profile{length, speed * planned_velocity_share * path_limit(s.direction_, yaw_per_mm, limits, [](const AxisLimits& l) { return l.max_velocity; }),
                              planned_acceleration_share * path_limit(s.direction_, yaw_per_mm, limits, [](const AxisLimits& l) { return l.max_acceleration; })};
  }
  s.duration_ = s.path_profile_.duration();
  return s;
}

bool Segment::circular(const AxisVector& start, const AxisVector& via, const AxisVector& end, bool face_centre,
                       const ArmLimits& limits, double speed, Segment& out) {
  const Eigen::Vector3d a = xyz(start);
  const Eigen::Vector3d ab = xyz(via) - a;
  const Eigen::Vector3d ac = xyz(end) - a;
  const Eigen::Vector3d n = ab.cross(ac);
  if (n.norm() < 1e-6 * std::max(1.0, ab.norm() * ac.norm())) return false;
  Segment s;
  s.kind_ = PathKind::CIRCULAR;
  s.face_centre_ = face_centre;
  s.centre_ = a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2 * n.squaredNorm());
  s.radius_ = (a - s.centre_).norm();
  s.u_ = (a - s.centre_) / s.radius_;
  s.w_ = n.normalized().cross(s.u_);
  const Eigen::Vector3d ce = xyz(end) - s.centre_;
  s.sweep_rad_ = std::atan2(ce.dot(s.w_), ce.dot(s.u_));
  if (s.sweep_rad_ <= 0) s.sweep_rad_ += 2 * M_PI;
  s.start_ = start;
  s.end_ = end;
  // Facing the centre, the wrist turns with the radius about the vertical (the arc's normal's z part).
  const double turn_sign = n.z() >= 0 ? 1.0 : -1.0;
  s.end_[3] = face_centre ? start[3] + turn_sign * s.sweep_rad_ * RAD_TO_DEG : start[3];
  const double yaw_per_mm = face_centre ? RAD_TO_DEG / s.radius_ : 0.0;
  const Eigen::Vector3d every_axis(1, 1, 1);  // an arc's tangent runs along every axis somewhere: the slowest bounds it
  s.path_profile_ = Profile{s.radius_ * s.sweep_rad_,
                            speed * planned_velocity_share * path_limit(every_axis, yaw_per_mm, limits, [](const AxisLimits& l) { return l.max_velocity; }),
                            planned_acceleration_share * path_limit(every_axis, yaw_per_mm, limits, [](const AxisLimits& l) { return l.max_acceleration; })};
  s.duration_ = s.path_profile_.duration();
  out = s;
  return true;
}

Segment Segment::continuing(double corner_speed) const {
  // The joints' law is in fractions of the way, not mm/s: a joint-interpolated motion comes to rest and
  // hands over within the blend distance like a stopping one.
  if (kind_ == PathKind::JOINT) return *this;
  Segment s = *this;
  s.path_profile_.end_velocity = corner_speed;
  s.duration_ = s.path_profile_.duration();
  if (s.kind_ == PathKind::POINT_TO_POINT) {
    s.duration_ = 0;
    for (auto& p : s.axis_profiles_) {
      p.end_velocity = corner_speed;
      s.duration_ = std::max(s.duration_, p.duration());
    }
  }
  return s;
}

Setpoint Segment::at(double t) const {
  Setpoint p;
  switch (kind_) {
    case PathKind::POINT_TO_POINT:
      for (std::size_t i = 0; i < axis_count; ++i) {
        double s = 0, v = 0;
        axis_profiles_[i].at(t, s, v);
        const double sign = end_[i] >= start_[i] ? 1.0 : -1.0;
        p.position[i] = start_[i] + sign * s;
        p.velocity[i] = sign * v;
      }
      return p;
    case PathKind::STRAIGHT: {
      double s = 0, v = 0;
      path_profile_.at(t, s, v);
      const double fraction = path_profile_.distance > 0 ? s / path_profile_.distance : 1.0;
      const double rate = path_profile_.distance > 0 ? v / path_profile_.distance : 0.0;
      for (std::size_t i = 0; i < axis_count; ++i) {
        p.position[i] = start_[i] + fraction * (end_[i] - start_[i]);
        p.velocity[i] = rate * (end_[i] - start_[i]);
      }
      return p;
    }
    case PathKind::CIRCULAR: {
      double s = 0, v = 0;
      path_profile_.at(t, s, v);
      const double phi = s / radius_;
      const Eigen::Vector3d pos = centre_ + radius_ * (std::cos(phi) * u_ + std::sin(phi) * w_);
      const Eigen::Vector3d vel = v * (-std::sin(phi) * u_ + std::cos(phi) * w_);
      for (int i = 0; i < 3; ++i) {
        p.position[i] = pos[i];
        p.velocity[i] = vel[i];
      }
      const double fraction = sweep_rad_ > 0 ? phi / sweep_rad_ : 1.0;
      p.position[3] = start_[3] + fraction * (end_[3] - start_[3]);
      p.velocity[3] = sweep_rad_ > 0 ? (end_[3] - start_[3]) * v / (radius_ * sweep_rad_) : 0.0;
      if (t >= duration_) {
        for (std::size_t i = 0; i < 3; ++i) p.position[i] = end_[i];
      }
      return p;
    }
    case PathKind::JOINT: {
      double fraction = 0, rate = 0;
      path_profile_.at(t, fraction, rate);
      if (path_profile_.distance <= 0) fraction = 1.0;
      const auto hint = static_cast<std::size_t>(std::lround(fraction * (yaw_hint_count - 1)));
      p.position = space_->axes_at(joints_of(fraction), yaw_hints_[hint]);
      // The tool's velocity is the kinematics' Jacobian times the joints' rates, taken numerically.
      constexpr double h = 1e-4;
      if (rate > 0) {
        const AxisVector ahead = space_->axes_at(joints_of(fraction + rate * h), p.position[3]);
        for (std::size_t i = 0; i < axis_count; ++i) p.velocity[i] = (ahead[i] - p.position[i]) / h;
      }
      return p;
    }
  }
  return p;
}

}  // namespace cellnet::arm
