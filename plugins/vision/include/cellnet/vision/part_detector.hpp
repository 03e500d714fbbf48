// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The part detector on an OpenCV image: threshold, contours, intensity-weighted moments.

#include <opencv2/core/mat.hpp>

#include "cellnet/vision/part_detection.hpp"

namespace cellnet::vision {

/// Finds every part in `image` (8-bit grey or BGR). Thread-safe; allocates.
PartDetections detect_parts(const cv::Mat& image, const DetectorOptions& options = {});

}  // namespace cellnet::vision
