// SPDX-License-Identifier: Apache-2.0
#include "cellnet/arm/kinematics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

namespace cellnet::arm {

namespace {

constexpr double DEG = M_PI / 180;

Eigen::Isometry3d link(const DhJoint& j, double theta_deg) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(theta_deg * DEG, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, j.d_mm));
  t.translate(Eigen::Vector3d(j.a_mm, 0, 0));
  t.rotate(Eigen::AngleAxisd(j.alpha_deg * DEG, Eigen::Vector3d::UnitX()));
  return t;
}

/// +1 or -1 for a twist of +-90 degrees (the closed form holds for these only).
double quarter_sign(double alpha_deg) { return alpha_deg > 0 ? 1.0 : -1.0; }
[[maybe_unused]] bool is_quarter(double alpha_deg) { return std::abs(std::abs(alpha_deg) - 90) < 1e-12; }

/// `q` moved by whole turns into [min, max], as near to `near` as possible; nullopt when no turn fits.
std::optional<double> fit_turn(double q, const DhJoint& j, double near) {
  std::optional<double> best;
  const double k0 = std::floor((j.min_deg - q) / 360.0);
  for (int k = 0; k < 4; ++k) {
    const double v = q + 360.0 * (k0 + k);
    if (v < j.min_deg - 1e-9 || v > j.max_deg + 1e-9) continue;
    if (!best || std::abs(v - near) < std::abs(*best - near)) best = std::clamp(v, j.min_deg, j.max_deg);
  }
  return best;
}

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

// PUMA 560 (standard DH after Corke's model): shoulder offset 150 mm, 432 mm upper arm and forearm; a
// 100 mm tool (flange and gripper). Rates are of the order of the real drives'.
ArmModel puma560() {
  ArmModel m;
  m.name = "puma560";
  m.joints = {DhJoint{0, 90, 0, 0, -160, 160, 150, 600},     DhJoint{431.8, 0, 0, 0, -45, 225, 150, 600},
              DhJoint{20.32, -90, 150.05, 0, -225, 45, 150, 600}, DhJoint{0, 90, 431.8, 0, -110, 170, 300, 1200},
              DhJoint{0, -90, 0, 0, -100, 100, 300, 1200},   DhJoint{0, 0, 0, 0, -266, 266, 300, 1200}};
  m.tool_mm = 100;
  m.ready = {0, 45, -180, 0, -45, 0};
  // Behind the tray, facing the station table, the shoulder at the table's height: the table and the tray of
  // station.pos are in reach from 0 to 150 mm above them (only the tray's far corner, 70 mm beyond
  // mobile_tray, folds joint 3 past its travel).
  m.base = Eigen::Translation3d(450, 600, 0) * Eigen::AngleAxisd(-90 * DEG, Eigen::Vector3d::UnitZ());
  return m;
}

// A modern six-axis arm with KUKA KR 6 R900's link lengths (KR AGILUS): 25 mm shoulder offset, 455 mm upper
// arm, 35 + 420 mm forearm, 80 mm flange; a 100 mm gripper.
ArmModel kr6_r900() {
  ArmModel m;
  m.name = "kr6_r900";
  m.joints = {DhJoint{25, -90, 400, 0, -170, 170, 360, 1500}, DhJoint{455, 0, 0, 0, -190, 45, 300, 1500},
              DhJoint{35, -90, 0, 0, -120, 156, 360, 1500},   DhJoint{0, 90, 420, 0, -185, 185, 380, 2000},
              DhJoint{0, -90, 0, 0, -120, 120, 380, 2000},    DhJoint{0, 0, 80, 0, -350, 350, 600, 2000}};
  m.tool_mm = 100;
  m.ready = {0, -45, 90, 0, -45, 0};
  // Behind the tray, mounted 200 mm below the table, so its shoulder (400 mm up) stands 200 mm above it.
  m.base = Eigen::Translation3d(450, 550, -200) * Eigen::AngleAxisd(-90 * DEG, Eigen::Vector3d::UnitZ());
  return m;
}

}  // namespace

std::optional<ArmModel> arm_model(std::string_view name) {
  if (name == "puma560") return puma560();
  if (name == "kr6_r900") return kr6_r900();
  return std::nullopt;
}

const char* arm_model_names() { return "puma560|kr6_r900"; }

Kinematics::Kinematics(ArmModel model, SingularityMargins margins) : model_(std::move(model)), margins_(margins) {
  [[maybe_unused]] const auto& j = model_.joints;
  assert(is_quarter(j[0].alpha_deg) && j[1].alpha_deg == 0 && is_quarter(j[2].alpha_deg));
  assert(j[3].a_mm == 0 && j[4].a_mm == 0 && j[5].a_mm == 0 && j[4].d_mm == 0);
  assert(is_quarter(j[3].alpha_deg) && is_quarter(j[4].alpha_deg) && j[5].alpha_deg == 0);
  assert(j[1].a_mm > 0);
}

Eigen::Isometry3d Kinematics::forward(const JointVector& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joint_count; ++i) t = t * link(model_.joints[i], q[i] + model_.joints[i].offset_deg);
  return t * Eigen::Translation3d(0, 0, model_.tool_mm);
}

std::string Kinematics::check_limits(const JointVector& q) const {
  for (std::size_t i = 0; i < joint_count; ++i) {
    const auto& j = model_.joints[i];
    if (q[i] < j.min_deg || q[i] > j.max_deg) {
      return "joint " + std::to_string(i + 1) + " at " + fmt(q[i]) + " degrees is outside its travel [" +
             fmt(j.min_deg) + ", " + fmt(j.max_deg) + "]";
    }
  }
  return {};
}

std::vector<Kinematics::Candidate> Kinematics::candidates(const Eigen::Isometry3d& pose, const JointVector& near) const {
  const auto& j = model_.joints;
  const Eigen::Isometry3d flange = pose * Eigen::Translation3d(0, 0, -model_.tool_mm);
  const Eigen::Matrix3d r = flange.linear();
  const Eigen::Vector3d w = flange.translation() - j[5].d_mm * r.col(2);  // the wrist centre
  const double s1 = quarter_sign(j[0].alpha_deg);
  const double s3 = quarter_sign(j[2].alpha_deg);
  const double s4 = quarter_sign(j[3].alpha_deg);
  const double s5 = quarter_sign(j[4].alpha_deg);
  const double offset = j[1].d_mm + j[2].d_mm;
  const double a2 = j[1].a_mm;
  const double a3 = j[2].a_mm;
  const double d4 = j[3].d_mm;

  std::vector<Candidate> out;
  const auto refuse_all = [&](int shoulder, int elbow, const std::string& why) {
    for (const int e : {1, -1}) {
      if (elbow != 0 && e != elbow) continue;
      for (const int wr : {1, -1}) out.push_back(Candidate{Branch{shoulder, e, wr}, std::nullopt, why});
    }
  };
  const double rho2 = w.x() * w.x() + w.y() * w.y();
  if (rho2 < offset * offset) {
    const std::string why = "unreachable: the wrist centre would lie within the shoulder offset (" + fmt(offset) +
                            " mm) of joint 1's axis";
    refuse_all(1, 0, why);
    refuse_all(-1, 0, why);
    return out;
  }
  const double u_abs = std::sqrt(rho2 - offset * offset);
  if (u_abs < margins_.shoulder_mm) {
    const std::string why = "singular: the wrist centre is " + fmt(u_abs) +
                            " mm from joint 1's axis (shoulder singularity)";
    refuse_all(1, 0, why);
    refuse_all(-1, 0, why);
    return out;
  }
  for (const int shoulder : {1, -1}) {
    const double u = shoulder * u_abs;
    const double t1 = std::atan2(w.y(), w.x()) - std::atan2(-s1 * offset, u);
    const double w1x = u - j[0].a_mm;
    const double w1y = s1 * (w.z() - j[0].d_mm);
    const double m = std::hypot(a3, d4);
    const double c = (w1x * w1x + w1y * w1y - a2 * a2 - a3 * a3 - d4 * d4) / (2 * a2 * m);
    if (std::abs(c) > 1) {
      refuse_all(shoulder, 0, "unreachable: the wrist centre is out of the arm's reach");
      continue;
    }
    if (std::sqrt(1 - c * c) < std::sin(margins_.elbow_deg * DEG)) {
      refuse_all(shoulder, 0, "singular: the elbow is within " + fmt(margins_.elbow_deg) +
                                  " degrees of stretched or folded (elbow singularity)");
      continue;
    }
    const double phi = std::atan2(s3 * d4, a3);
    for (const int elbow : {1, -1}) {
      const double t3 = phi + elbow * std::acos(c);
      const double big_a = a2 + a3 * std::cos(t3) + s3 * d4 * std::sin(t3);
      const double big_b = a3 * std::sin(t3) - s3 * d4 * std::cos(t3);
      const double t2 = std::atan2(w1y, w1x) - std::atan2(big_b, big_a);
      const Eigen::Isometry3d t03 = link(j[0], t1 / DEG) * link(j[1], t2 / DEG) * link(j[2], t3 / DEG);
      const Eigen::Matrix3d r36 = t03.linear().transpose() * r;
      const double sin5_abs = std::hypot(r36(0, 2), r36(1, 2));
      if (sin5_abs < std::sin(margins_.wrist_deg * DEG)) {
        refuse_all(shoulder, elbow, "singular: joint 5 is within " + fmt(margins_.wrist_deg) +
                                        " degrees of 0, axes 4 and 6 line up (wrist singularity)");
        continue;
      }
      for (const int wrist : {1, -1}) {
        const double sin5 = wrist * sin5_abs;
        const double t5 = std::atan2(sin5, -s4 * s5 * r36(2, 2));
        const double t4 = std::atan2(s5 * wrist * r36(1, 2), s5 * wrist * r36(0, 2));
        const double t6 = std::atan2(-s4 * wrist * r36(2, 1), s4 * wrist * r36(2, 0));
        const std::array<double, joint_count> theta = {t1, t2, t3, t4, t5, t6};
        Candidate candidate{Branch{shoulder, elbow, wrist}, JointVector{}, {}};
        for (std::size_t i = 0; i < joint_count && candidate.joints; ++i) {
          const double angle = theta[i] / DEG - j[i].offset_deg;
          if (const auto fitted = fit_turn(angle, j[i], near[i])) {
            (*candidate.joints)[i] = *fitted;
          } else {
            candidate.joints.reset();
            candidate.error = "outside the joints' travel: joint " + std::to_string(i + 1) + " would be at " +
                              fmt(std::remainder(angle, 360.0)) + " degrees, travel [" + fmt(j[i].min_deg) + ", " +
                              fmt(j[i].max_deg) + "]";
          }
        }
        out.push_back(std::move(candidate));
      }
    }
  }
  return out;
}

Kinematics::Branch Kinematics::branch_of(const JointVector& q) const {
  const auto& j = model_.joints;
  std::array<double, joint_count> theta{};
  for (std::size_t i = 0; i < joint_count; ++i) theta[i] = (q[i] + j[i].offset_deg) * DEG;
  const double s3 = quarter_sign(j[2].alpha_deg);
  const double big_a = j[1].a_mm + j[2].a_mm * std::cos(theta[2]) + s3 * j[3].d_mm * std::sin(theta[2]);
  const double big_b = j[2].a_mm * std::sin(theta[2]) - s3 * j[3].d_mm * std::cos(theta[2]);
  const double u = j[0].a_mm + big_a * std::cos(theta[1]) - big_b * std::sin(theta[1]);
  const double phi = std::atan2(s3 * j[3].d_mm, j[2].a_mm);
  return Branch{u >= 0 ? 1 : -1, std::sin(theta[2] - phi) >= 0 ? 1 : -1, std::sin(theta[4]) >= 0 ? 1 : -1};
}

InverseResult Kinematics::inverse(const Eigen::Isometry3d& pose, const JointVector& near) const {
  InverseResult result;
  std::string singular;
  std::string limits;
  std::string reach;
  for (auto& c : candidates(pose, near)) {
    if (c.joints) {
      result.solutions.push_back(*c.joints);
    } else {
      (c.error.starts_with("singular") ? singular : c.error.starts_with("outside") ? limits : reach) = c.error;
    }
  }
  if (result.solutions.empty()) result.error = !singular.empty() ? singular : !limits.empty() ? limits : reach;
  return result;
}

std::optional<JointVector> Kinematics::nearest(const Eigen::Isometry3d& pose, const JointVector& near,
                                               std::string& error) const {
  // The arm keeps its configuration (shoulder, elbow, wrist): going over to another branch would swing it
  // through a singularity, so a pose its branch cannot take is refused, not reached the other way round.
  const Branch branch = branch_of(near);
  for (auto& c : candidates(pose, near)) {
    if (!(c.branch == branch)) continue;
    if (!c.joints) error = c.error;
    return c.joints;
  }
  error = "no solution";  // candidates() answers every branch
  return std::nullopt;
}

}  // namespace cellnet::arm
