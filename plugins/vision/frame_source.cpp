// SPDX-License-Identifier: Apache-2.0
#include "frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "capture_source.hpp"
#include "directory_source.hpp"
#include "sim_camera.hpp"

namespace cellnet::vision {

std::span<const plugin::ParamSpec> frame_source_parameters() {
  using plugin::ParamType;
  static const plugin::ParamSpec table[] = {
      {.name = "source", .type = ParamType::STRING,
       .help = "sim, dir:PATH (a folder of images) or capture:N|URL|FILE (a camera, a stream, a video file; default: sim with backend sim, capture:0 otherwise)"},
      {.name = "camera.noise", .type = ParamType::NUMBER, .default_value = "3",
       .help = "the simulated camera's sensor noise, grey levels", .min = 0},
      {.name = "camera.supersample", .type = ParamType::NUMBER, .default_value = "4",
       .help = "the simulated camera's samples per pixel along each axis", .min = 1},
      {.name = "sim.empty_table", .type = ParamType::BOOL, .default_value = "false",
       .help = "the simulated camera sees a bare table"},
  };
  return table;
}

std::unique_ptr<FrameSource> make_frame_source(const plugin::Params& params, const plugin::ParamValues& values,
                                               const CameraCalibration& calibration, std::string& error) {
  const auto backend = params.find("backend");
  const bool simulated = backend == params.end() || backend->second == "sim";
  const std::string source = values.has("source") ? values.text("source") : simulated ? "sim" : "capture:0";
  if (source == "sim") {
    sim::World world = sim::World::attach(params, error);
    if (!world.attached()) return nullptr;
    RenderOptions look;
    look.noise_sigma = values.number("camera.noise");
    look.supersample = static_cast<int>(values.number("camera.supersample"));
    return std::make_unique<SimCamera>(std::move(world), calibration, look, values.flag("sim.empty_table"));
  }
  if (source.rfind("dir:", 0) == 0 && source.size() > 4) {
    std::filesystem::path folder = source.substr(4);
    const auto config_dir = params.find("config_dir");
    if (folder.is_relative()) folder = std::filesystem::path(config_dir == params.end() ? "." : config_dir->second) / folder;
    if (!std::filesystem::is_directory(folder)) {
      error = "parameter 'source': " + folder.string() + " is no folder";
      return nullptr;
    }
    return std::make_unique<DirectorySource>(folder);
  }
  if (source.rfind("capture:", 0) == 0 && source.size() > 8) {
    const std::string target = source.substr(8);
    const bool device = std::all_of(target.begin(), target.end(), [](unsigned char c) { return std::isdigit(c); });
    if (device || target.find("://") != std::string::npos) return std::make_unique<CaptureSource>(target);
    // Anything else is a video file, named like every path in a cell file: relative to the file.
    std::filesystem::path file = target;
    const auto config_dir = params.find("config_dir");
    if (file.is_relative()) file = std::filesystem::path(config_dir == params.end() ? "." : config_dir->second) / file;
    if (!std::filesystem::is_regular_file(file)) {
      error = "parameter 'source': capture:" + target + ": no video file " + file.string() +
              " (capture:N is a camera, capture:URL a stream)";
      return nullptr;
    }
    return std::make_unique<CaptureSource>(file.string(), true);
  }
  error = "parameter 'source': `source` must be sim, dir:PATH or capture:N|URL|FILE, not '" + source + "'";
  return nullptr;
}

}  // namespace cellnet::vision
