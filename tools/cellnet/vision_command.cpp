// SPDX-License-Identifier: Apache-2.0
// `cellnet vision detect IMAGE... [--json] [--annotate OUT.png]`: the vision device's part detector on image
// files, so a user can check a camera set-up (lighting, threshold, minimum area) before the cell runs, and see
// what it found drawn on the image. The options are parsed here; the detector runs in
// libcellnet_vision_command.so (vision_detect_library.h), loaded only by this command.
#include <iostream>

#include "cellnet/plugin_host/own_library.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "vision_detect_library.h"

namespace cellnet::cli {
namespace {

class VisionCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("vision", "Tools of the vision device: detect runs its part detector on image files");
    sub->require_subcommand(1, 1);
    detect_ = sub->add_subcommand("detect", "Detect parts in image files: centre (px, x right, y down) and the "
                                            "angle of the long edge from +x towards +y in [0, 180)");
    detect_->add_option("IMAGE", images_, "image files (PNG, JPEG, BMP, TIFF, PGM, ...)")->required();
    detect_->add_flag("--json", json_, "print a JSON list, one {image, parts} object per image");
    detect_->add_option("--threshold", threshold_, "fixed grey level 0..255 (default: Otsu's threshold)")
        ->check(CLI::Range(0.0, 255.0));
    detect_->add_option("--polarity", polarity_, "parts are bright, dark, or auto (the smaller class)")
        ->check(CLI::IsMember({"auto", "bright", "dark"}));
    detect_->add_option("--min-area", min_area_, "ignore blobs smaller than this many pixels")
        ->check(CLI::NonNegativeNumber);
    detect_->add_option("--min-contrast", min_contrast_, "grey levels parts must differ from the table by")
        ->check(CLI::NonNegativeNumber);
    detect_->add_option("--annotate", annotate_,
                        "draw each part's contour (green), centre (red cross) and angle (cyan line along the long "
                        "edge, labelled) on the image and write it to OUT.png (one IMAGE only)");
    return sub;
  }

  int run() override {
    if (!annotate_.empty() && images_.size() != 1) {
      std::cerr << "cellnet vision detect: --annotate draws on one image; give exactly one IMAGE\n";
      return USAGE;
    }
    const auto entry = plugin::load_library_entry(CELLNET_VISION_COMMAND_LIBRARY, CELLNET_VISION_DETECT_ENTRY_NAME,
                                                  plugin::own_library_dirs(plugin::this_program()));
    if (entry.function == nullptr) {
      std::cerr << "cellnet vision detect: " << entry.error << "\n";
      return REFUSED;
    }
    std::vector<const char*> images;
    for (const auto& image : images_) images.push_back(image.c_str());
    cellnet_vision_detect_request request{};
    request.version = CELLNET_VISION_DETECT_VERSION;
    request.size = sizeof request;
    request.images = images.data();
    request.image_count = images.size();
    request.json = json_ ? 1 : 0;
    request.threshold = threshold_;
    request.polarity = polarity_ == "bright" ? CELLNET_VISION_POLARITY_BRIGHT
                       : polarity_ == "dark" ? CELLNET_VISION_POLARITY_DARK
                                             : CELLNET_VISION_POLARITY_AUTO;
    request.min_area_px = min_area_;
    request.min_contrast = min_contrast_;
    request.annotate = annotate_.empty() ? nullptr : annotate_.c_str();
    return reinterpret_cast<cellnet_vision_detect_fn>(entry.function)(&request);
  }

 private:
  CLI::App* detect_ = nullptr;
  std::vector<std::string> images_;
  bool json_ = false;
  double threshold_ = -1;
  std::string polarity_ = "auto";
  double min_area_ = -1;      // the detector's default (DetectorOptions), filled in by the library
  double min_contrast_ = -1;
  std::string annotate_;
};

}  // namespace

std::unique_ptr<Command> make_vision_command() { return std::make_unique<VisionCommand>(); }

}  // namespace cellnet::cli
