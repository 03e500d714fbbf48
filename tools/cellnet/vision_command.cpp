// SPDX-License-Identifier: Apache-2.0
// `cellnet vision detect IMAGE... [--json] [--annotate OUT.png]`: the vision device's part detector on image
// files, so a user can check a camera set-up (lighting, threshold, minimum area) before the cell runs, and see
// what it found drawn on the image.
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/vision/image_file_detection.hpp"
#include "cli.hpp"
#include "commands.hpp"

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
    vision::DetectorOptions options;
    if (threshold_ >= 0) options.threshold = threshold_;
    options.polarity = polarity_ == "bright" ? vision::Polarity::BRIGHT
                       : polarity_ == "dark" ? vision::Polarity::DARK
                                             : vision::Polarity::AUTO;
    options.min_area_px = min_area_;
    options.min_contrast = min_contrast_;
    auto report = nlohmann::json::array();
    std::ostringstream text;
    text << std::fixed << std::setprecision(2);
    int exit_code = OK;
    for (const auto& image : images_) {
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
      if (!annotate_.empty()) {
        if (!vision::write_annotated_image(image, *found, annotate_, error)) {
          std::cerr << base::format_compiler_style({{annotate_}, error}) << "\n";
          exit_code = REFUSED;
        } else {
          text << "  drawn on " << annotate_ << "\n";
        }
      }
    }
    // An unreadable image refuses the whole run (exit 1), but what could be read is still reported.
    std::cout << (json_ ? report.dump(2) + "\n" : text.str());
    return exit_code;
  }

 private:
  CLI::App* detect_ = nullptr;
  std::vector<std::string> images_;
  bool json_ = false;
  double threshold_ = -1;
  std::string polarity_ = "auto";
  double min_area_ = vision::DetectorOptions{}.min_area_px;
  double min_contrast_ = vision::DetectorOptions{}.min_contrast;
  std::string annotate_;
};

}  // namespace

std::unique_ptr<Command> make_vision_command() { return std::make_unique<VisionCommand>(); }

}  // namespace cellnet::cli
