// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Writes taught positions into a position-data file (teach-in, paper section 4.2: "reference
/// positions set by a separate teaching method"), keeping its comments, its layout and the other positions.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace cellnet::robot {

/// `text` (position data) with `name` taught at `relative` (in `frame`, "" for the base frame): its line
/// replaced where it stands, its trailing comment kept, or a new line appended; every other line unchanged.
std::string with_position(const std::string& text, const std::string& name, const Eigen::Isometry3d& relative,
                          const std::string& frame);

/// `text` with precision point `name` taught at an articulated arm's joint angles (degrees), written
/// `name joints j1 ... j6`, its line replaced or appended like with_position's.
std::string with_joints(const std::string& text, const std::string& name, const std::vector<double>& angles_deg);

/// Teaches `name` into the file at `path` (created when missing) through with_position, replacing the file
/// at once (a temporary file renamed over it); "" or why not. Blocks on the file system.
std::string record_position(const std::string& path, const std::string& name, const Eigen::Isometry3d& relative,
                            const std::string& frame);

/// Teaches precision point `name` into the file at `path` through with_joints, like record_position.
std::string record_joints(const std::string& path, const std::string& name, const std::vector<double>& angles_deg);

}  // namespace cellnet::robot
