// SPDX-License-Identifier: Apache-2.0
#include "cellnet/mobile/pose_estimator.hpp"

#include <Eigen/Dense>
#include <cassert>
#include <cmath>

namespace cellnet::mobile {

namespace {
/// 99.9 % of chi-square with two degrees of freedom: a sighting beyond this is not the landmark expected.
constexpr double GATE = 13.8;
}  // namespace

PoseEstimator::PoseEstimator(Pose start, EstimatorNoise noise) : noise_(noise) {
  x_ << start.x, start.y, start.theta, 0;
  p_ = Eigen::Vector4d(noise.start_mm * noise.start_mm, noise.start_mm * noise.start_mm,
                       noise.start_rad * noise.start_rad, noise.start_drift_rad_s * noise.start_drift_rad_s)
           .asDiagonal();
}

PoseEstimator::PoseEstimator(const EstimateMemory& memory, EstimatorNoise noise) : noise_(noise) {
  assert(memory.valid);
  x_ = Eigen::Map<const Eigen::Vector4d>(memory.state);
  p_ = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(memory.covariance);
}

EstimateMemory PoseEstimator::memory() const {
  EstimateMemory out;
  out.valid = true;
  Eigen::Map<Eigen::Vector4d>(out.state) = x_;
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.covariance) = p_;
  return out;
}

void PoseEstimator::predict(double left_mm, double right_mm, double gyro_rad_s, double dt) {
  const double d = (left_mm + right_mm) / 2;
  const double turn = (gyro_rad_s - x_(3)) * dt;
  const double mid = x_(2) + turn / 2;  // the heading halfway through the step
  const double c = std::cos(mid);
  const double s = std::sin(mid);
  x_(0) += d * c;
  x_(1) += d * s;
  x_(2) = wrap_angle(x_(2) + turn);

  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = -d * s;
  f(0, 3) = d * s * dt / 2;
  f(1, 2) = d * c;
  f(1, 3) = -d * c * dt / 2;
  f(2, 3) = -dt;
  // The noise enters through the distance (both encoders), the turn (gyro) and the drift's walk.
  Eigen::Matrix<double, 4, 3> g = Eigen::Matrix<double, 4, 3>::Zero();
  g(0, 0) = c;
  g(1, 0) = s;
  g(0, 1) = -d * s / 2;
  g(1, 1) = d * c / 2;
  g(2, 1) = 1;
  g(3, 2) = 1;
  const double wheel_var = noise_.encoder_mm_per_sqrt_mm * noise_.encoder_mm_per_sqrt_mm *
                           (std::abs(left_mm) + std::abs(right_mm)) / 4;  // the mean of two wheels
  const double turn_var = noise_.gyro_rad_s * noise_.gyro_rad_s * dt * dt;
  const double drift_var = noise_.gyro_drift_walk * noise_.gyro_drift_walk * dt;
  const Eigen::Vector3d q(wheel_var, turn_var, drift_var);
  p_ = f * p_ * f.transpose() + g * q.asDiagonal() * g.transpose();
}

bool PoseEstimator::correct(const Landmark& landmark, const Sighting& sighting) {
  const double dx = landmark.at.x - x_(0);
  const double dy = landmark.at.y - x_(1);
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  if (r < 1) return false;  // standing on the landmark: its bearing says nothing
  Eigen::Vector2d innovation(sighting.range_mm - r, wrap_angle(sighting.bearing_rad - (std::atan2(dy, dx) - x_(2))));
  Eigen::Matrix<double, 2, 4> h;
  h << -dx / r, -dy / r, 0, 0, dy / r2, -dx / r2, -1, 0;
  const Eigen::Matrix2d noise =
      Eigen::Vector2d(noise_.range_mm * noise_.range_mm, noise_.bearing_rad * noise_.bearing_rad).asDiagonal();
  const Eigen::Matrix2d s = h * p_ * h.transpose() + noise;
  const Eigen::Matrix2d s_inverse = s.inverse();
  if (innovation.dot(s_inverse * innovation) > GATE) return false;
  const Eigen::Matrix<double, 4, 2> k = p_ * h.transpose() * s_inverse;
  x_ += k * innovation;
  x_(2) = wrap_angle(x_(2));
  // Joseph form: stays symmetric and positive over thousands of corrections.
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * h;
  p_ = i_kh * p_ * i_kh.transpose() + k * noise * k.transpose();
  return true;
}

double PoseEstimator::position_sigma_mm() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(p_.topLeftCorner<2, 2>());
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

}  // namespace cellnet::mobile
