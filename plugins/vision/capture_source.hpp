#pragma once
// Frames from a real camera: a device number (V4L2) or a URL / file cv::VideoCapture opens.

#include <opencv2/videoio.hpp>

#include "frame_source.hpp"

namespace cellnet::vision {

/// A cv::VideoCapture, opened lazily and re-opened after a failed grab (a camera unplugged and back).
class CaptureSource final : public FrameSource {
 public:
  explicit CaptureSource(std::string target) : target_(std::move(target)) {}
  bool grab(cv::Mat& frame, std::string& error) override;

 private:
  bool open(std::string& error);

  std::string target_;
  cv::VideoCapture capture_;
};

}  // namespace cellnet::vision
