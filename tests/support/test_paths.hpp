// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where tests find the project's files, and a scratch directory per test.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace cellnet::test {

/// A file of the source tree, e.g. source_path("nets/fig02_robotic_action.yaml").
inline std::string source_path(const std::string& relative) { return std::string(CELLNET_SOURCE_DIR) + "/" + relative; }

/// The action (a YAML flow mapping) of an arm place running the nets' program PROGRAM (nets/programs/) with the
/// station's position data.
inline std::string station_arm_action(const std::string& command, const std::string& program) {
  const std::string programs = source_path("nets/programs");
  return "{device: arm, command: " + command + ", program: " + programs + "/" + program + ", positions: " + programs +
         "/station.pos, timeout: 300}";
}

/// A fresh directory for the running test, removed and re-made on each call.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(CELLNET_BINARY_DIR) / "test-scratch" /
                              (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `dir/name` and returns the path.
inline std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto path = dir / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace cellnet::test
