// SPDX-License-Identifier: Apache-2.0
#include "cellnet/mobile/onboard_pose.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "cellnet/mobile/text_lines.hpp"

namespace cellnet::mobile {

const std::vector<Landmark>& default_landmarks() {
  // Marks on walls and machines the camera passes on every leg home -> station -> depository -> home.
  static const std::vector<Landmark> marks = {{1, {1200, 1100}}, {2, {2600, 1600}}, {3, {3600, -200}},
                                              {4, {5600, -2200}}, {5, {4400, -2000}}, {6, {2000, -900}},
                                              {7, {-600, 400}},   {8, {600, -700}},   {9, {3300, 900}}};
  return marks;
}

bool parse_landmarks(const std::string& text, std::vector<Landmark>& out, std::string& error) {
  out.clear();
  if (text == "none") return true;
  const bool read = for_each_item(text, [&](std::istringstream& fields) {
    Landmark mark{static_cast<int>(out.size()) + 1, {}};
    std::string rest;
    if (!(fields >> mark.at.x >> mark.at.y) || (fields >> rest)) {
      error = "landmarks must be X,Y;X,Y;... (mm) or none, not '" + text + "' (landmark " +
              std::to_string(mark.id) + ")";
      return false;
    }
    out.push_back(mark);
    return true;
  });
  if (read && out.empty()) error = "landmarks must be X,Y;X,Y;... (mm) or none, not '" + text + "'";
  return read && !out.empty();
}

OnBoardPose::OnBoardPose(PoseSensing sensing) : sensing_(std::move(sensing)), sensors_(sensing_.sensors, sensing_.seed) {}

Pose OnBoardPose::believed(const EstimateMemory& memory, const Pose& truth) {
  return memory.valid ? Pose{memory.state[0], memory.state[1], memory.state[2]} : truth;
}

void OnBoardPose::update(const Pose& before, const Pose& after, double dt, double now, EstimateMemory& memory) {
  const Odometry odometry = sensors_.odometry(before, after, dt);
  const bool moved = odometry.left_mm != 0 || odometry.right_mm != 0;
  const bool look = now >= next_sighting_s_;
  if (!moved && !look && memory.valid) return;
  PoseEstimator estimator = memory.valid ? PoseEstimator(memory, sensing_.filter) : PoseEstimator(before, sensing_.filter);
  if (moved) estimator.predict(odometry.left_mm, odometry.right_mm, odometry.gyro_rad_s, dt);
  if (look) {
    next_sighting_s_ = now + sensing_.camera_period_s;
    for (const auto& seen : sensors_.sightings(after, sensing_.landmarks)) {
      const auto mark = std::find_if(sensing_.landmarks.begin(), sensing_.landmarks.end(),
                                     [&](const Landmark& l) { return l.id == seen.id; });
      if (mark != sensing_.landmarks.end()) estimator.correct(*mark, seen);
    }
  }
  memory = estimator.memory();
}

}  // namespace cellnet::mobile
