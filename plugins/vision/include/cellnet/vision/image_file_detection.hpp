// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The part detector on an image file, for callers that do not use OpenCV themselves.

#include <optional>
#include <string>

#include "cellnet/vision/part_detection.hpp"

namespace cellnet::vision {

/// Reads the image at `path` and detects its parts; nullopt with `error` set ("PATH: why") when the file
/// cannot be read as an image.
std::optional<PartDetections> detect_parts_in_file(const std::string& path, const DetectorOptions& options,
                                                   std::string& error);

}  // namespace cellnet::vision
