// SPDX-License-Identifier: Apache-2.0
// The detector on a file: what `cellnet vision detect` runs, so a user checks a camera set-up with the
// same code the vision device uses.
#include "cellnet/vision/image_file_detection.hpp"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "cellnet/vision/part_annotation.hpp"
#include "cellnet/vision/part_detector.hpp"

namespace cellnet::vision {

std::optional<PartDetections> detect_parts_in_file(const std::string& path, const DetectorOptions& options,
                                                   std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = "no such image file";
    return std::nullopt;
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    error = std::string("cannot read the image: ") + e.what();
    return std::nullopt;
  }
  if (image.empty()) {
    error = "not an image OpenCV can read (PNG, JPEG, BMP, TIFF, PGM, ...)";
    return std::nullopt;
  }
  return detect_parts(image, options);
}

bool write_annotated_image(const std::string& image_path, const PartDetections& parts, const std::string& out_path,
                           std::string& error) {
  try {
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
    if (image.empty()) {
      error = "cannot read the image again to draw on it";
      return false;
    }
    if (!cv::imwrite(out_path, annotate_parts(image, parts))) {
      error = "cannot write the annotated image (is the extension one OpenCV writes: .png, .jpg, .bmp, ...?)";
      return false;
    }
  } catch (const cv::Exception& e) {
    error = std::string("cannot write the annotated image: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace cellnet::vision
