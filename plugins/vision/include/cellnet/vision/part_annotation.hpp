// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file What the detector found, drawn on the image it looked at: `cellnet vision detect --annotate`.

#include <opencv2/core/mat.hpp>

#include "cellnet/vision/part_detection.hpp"

namespace cellnet::vision {

/// Colours of the drawing (BGR), so tests find what was drawn.
inline const cv::Scalar ANNOTATION_CONTOUR{0, 255, 0};  ///< green outline
inline const cv::Scalar ANNOTATION_CENTRE{0, 0, 255};   ///< red cross on the centre
inline const cv::Scalar ANNOTATION_ANGLE{255, 255, 0};  ///< cyan line along the long edge, and the label

/// A colour copy of `image` (grey or BGR) with each part's contour, a cross on its centre and a line through it
/// along the long edge (half the part's length each way), labelled with its number and angle. Allocates.
cv::Mat annotate_parts(const cv::Mat& image, const PartDetections& parts);

}  // namespace cellnet::vision
