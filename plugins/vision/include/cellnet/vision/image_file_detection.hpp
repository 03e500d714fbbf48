// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The part detector on an image file, for callers that do not use OpenCV themselves.

#include <optional>
#include <string>

#include "cellnet/vision/part_detection.hpp"

namespace cellnet::vision {

/// Reads the image at `path` and detects its parts; nullopt with `error` set (why, without the path: the caller
/// names the file in its own form) when the file cannot be read as an image.
std::optional<PartDetections> detect_parts_in_file(const std::string& path, const DetectorOptions& options,
                                                   std::string& error);

/// Reads the image at `image_path`, draws `parts` on it (annotate_parts) and writes it to `out_path` (format from
/// the extension, as OpenCV's imwrite chooses it). False with `error` set (why, without a path) when it cannot.
bool write_annotated_image(const std::string& image_path, const PartDetections& parts, const std::string& out_path,
                           std::string& error);

}  // namespace cellnet::vision
