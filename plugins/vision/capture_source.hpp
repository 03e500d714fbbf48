// SPDX-License-Identifier: Apache-2.0
#pragma once
// Frames from a real camera: a device number (V4L2), a URL, or a video file cv::VideoCapture opens.

#include <opencv2/videoio.hpp>

#include "frame_source.hpp"

namespace cellnet::vision {

/// A cv::VideoCapture, opened lazily and re-opened after a failed grab (a camera unplugged and back). A video
/// file plays like a camera that takes one frame per grab, in order, starting over after the last.
class CaptureSource final : public FrameSource {
 public:
  /// `target`: a device number, a URL, or a file; `file` says it is a file (its end is not a fault).
  explicit CaptureSource(std::string target, bool file = false) : target_(std::move(target)), file_(file) {}
  bool grab(cv::Mat& frame, std::string& error) override;

 private:
  bool open(std::string& error);

  std::string target_;
  bool file_;
  cv::VideoCapture capture_;
};

}  // namespace cellnet::vision
