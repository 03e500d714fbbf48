// SPDX-License-Identifier: Apache-2.0
#pragma once
// Frames from a folder of image files, in file-name order, starting over after the last: a camera
// stand-in at a test rig, or recorded frames played back.

#include <filesystem>
#include <vector>

#include "frame_source.hpp"

namespace cellnet::vision {

/// Each grab reads the next image file of a folder.
class DirectorySource final : public FrameSource {
 public:
  explicit DirectorySource(std::filesystem::path folder) : folder_(std::move(folder)) {}
  /// Lists the folder's images again on every pass, so files added while the cell runs are seen.
  bool grab(cv::Mat& frame, std::string& error) override;

 private:
  std::filesystem::path folder_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
};

}  // namespace cellnet::vision
