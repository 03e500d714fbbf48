// SPDX-License-Identifier: Apache-2.0
#include "capture_source.hpp"

#include <cctype>
#include <algorithm>

namespace cellnet::vision {

bool CaptureSource::open(std::string& error) {
  if (capture_.isOpened()) return true;
  const bool number = !target_.empty() && std::all_of(target_.begin(), target_.end(), [](unsigned char c) { return std::isdigit(c); });
  try {
    if (number) {
      capture_.open(std::stoi(target_));
    } else {
      capture_.open(target_);
    }
  } catch (const cv::Exception& e) {
    error = "capture:" + target_ + ": " + e.what();
    return false;
  }
  if (!capture_.isOpened()) {
    error = "capture:" + target_ + (file_ ? ": the video file cannot be opened" : ": the camera cannot be opened");
    return false;
  }
  return true;
}

bool CaptureSource::grab(cv::Mat& frame, std::string& error) {
  if (!open(error)) return false;
  if (capture_.read(frame) && !frame.empty()) return true;
  capture_.release();
  if (file_) {
    // The end of the file: play it again from its first frame, as dir: starts over after its last image.
    if (!open(error)) return false;
    if (capture_.read(frame) && !frame.empty()) return true;
    capture_.release();
  }
  error = "capture:" + target_ + ": no frame";
  return false;
}

}  // namespace cellnet::vision
