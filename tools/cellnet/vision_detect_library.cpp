// SPDX-License-Identifier: Apache-2.0
// The body of `cellnet vision detect`, in a library of its own (vision_detect_library.h says why): the part
// detector on each image file, its report as text or JSON, and the annotated image.
#include "vision_detect_library.h"

#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/vision/image_file_detection.hpp"
#include "cli.hpp"

namespace cellnet::cli {
namespace {

vision::DetectorOptions detector_options(const cellnet_vision_detect_request& request) {
  vision::DetectorOptions options;
  if (request.threshold >= 0) options.threshold = request.threshold;
  options.polarity = request.polarity == CELLNET_VISION_POLARITY_BRIGHT ? vision::Polarity::BRIGHT
                     : request.polarity == CELLNET_VISION_POLARITY_DARK ? vision::Polarity::DARK
                                                                        : vision::Polarity::AUTO;
  if (request.min_area_px >= 0) options.min_area_px = request.min_area_px;
  if (request.min_contrast >= 0) options.min_contrast = request.min_contrast;
  return options;
}

int detect_in_files(const cellnet_vision_detect_request& request) {
  const auto options = detector_options(request);
  const std::string annotate = request.annotate != nullptr ? request.annotate : "";
  auto report = nlohmann::json::array();
  std::ostringstream text;
  text << std::fixed << std::setprecision(2);
  int exit_code = OK;
  for (std::size_t i = 0; i < request.image_count; ++i) {
    const std::string image = request.images[i];
    std::string error;
    const auto found = vision::detect_parts_in_file(image, options, error);
    if (!found) {
      std::cerr << base::format_compiler_style({{image}, error}) << "\n";
      exit_code = REFUSED;
      continue;
    }
    auto parts = nlohmann::json::array();
    text << image << ": " << found->size() << (found->size() == 1 ? " part" : " parts") << "\n";
    for (const auto& p : *found) {
      parts.push_back({{"x", p.x_px}, {"y", p.y_px}, {"angle_deg", p.angle_deg}, {"length", p.length_px},
                       {"width", p.width_px}, {"area", p.area_px}, {"square", p.square}});
      text << "  x " << p.x_px << "  y " << p.y_px << "  angle " << p.angle_deg << (p.square ? " (square)" : "")
           << "  size " << p.length_px << " x " << p.width_px << "\n";
    }
    report.push_back({{"image", image}, {"parts", parts}});
    if (!annotate.empty()) {
      if (!vision::write_annotated_image(image, *found, annotate, error)) {
        std::cerr << base::format_compiler_style({{annotate}, error}) << "\n";
        exit_code = REFUSED;
      } else {
        text << "  drawn on " << annotate << "\n";
      }
    }
  }
  // An unreadable image refuses the whole run (exit 1), but what could be read is still reported.
  std::cout << (request.json != 0 ? report.dump(2) + "\n" : text.str());
  return exit_code;
}

}  // namespace
}  // namespace cellnet::cli

extern "C" __attribute__((visibility("default"))) int cellnet_vision_detect_main(
    const cellnet_vision_detect_request* request) {
  // The binary and this library come from one build; another layout is a stale install, not a user's error.
  if (request == nullptr || request->version != CELLNET_VISION_DETECT_VERSION ||
      request->size < sizeof(cellnet_vision_detect_request)) {
    std::cerr << "cellnet vision detect: " CELLNET_VISION_COMMAND_LIBRARY
                 " is of another cellnet release than this binary; reinstall cellnet\n";
    return cellnet::cli::REFUSED;
  }
  return cellnet::cli::detect_in_files(*request);
}
