// SPDX-License-Identifier: Apache-2.0
#include "directory_source.hpp"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>

namespace cellnet::vision {

bool DirectorySource::grab(cv::Mat& frame, std::string& error) {
  if (next_ >= files_.size()) {
    files_.clear();
    next_ = 0;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder_, ec)) {
      if (entry.is_regular_file()) files_.push_back(entry.path());
    }
    if (ec) {
      error = folder_.string() + ": " + ec.message();
      return false;
    }
    std::sort(files_.begin(), files_.end());
  }
  if (files_.empty()) {
    error = folder_.string() + ": no image in the folder";
    return false;
  }
  const auto& file = files_[next_++];
  frame = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (frame.empty()) {
    error = file.string() + ": not an image OpenCV can read";
    return false;
  }
  return true;
}

}  // namespace cellnet::vision
