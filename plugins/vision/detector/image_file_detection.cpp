// SPDX-License-Identifier: Apache-2.0
// The detector on a file: what `cellnet vision detect` runs, so a user checks a camera set-up with the
// same code the vision device uses.
#include "cellnet/vision/image_file_detection.hpp"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "cellnet/vision/part_detector.hpp"

namespace cellnet::vision {

std::optional<PartDetections> detect_parts_in_file(const std::string& path, const DetectorOptions& options,
                                                   std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = path + ": no such image file";
    return std::nullopt;
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    error = path + ": cannot read the image: " + e.what();
    return std::nullopt;
  }
  if (image.empty()) {
    error = path + ": not an image OpenCV can read (PNG, JPEG, BMP, TIFF, PGM, ...)";
    return std::nullopt;
  }
  return detect_parts(image, options);
}

}  // namespace cellnet::vision
