#include "frame_source.hpp"

#include <filesystem>

#include "capture_source.hpp"
#include "directory_source.hpp"
#include "sim_camera.hpp"

namespace cellnet::vision {

std::unique_ptr<FrameSource> make_frame_source(const plugin::Params& params, const CameraCalibration& calibration,
                                               std::string& error) {
  const auto get = [&](const std::string& key, const std::string& fallback) {
    const auto it = params.find(key);
    return it == params.end() ? fallback : it->second;
  };
  const std::string source = get("source", get("backend", "sim") == "sim" ? "sim" : "capture:0");
  if (source == "sim") {
    sim::World world = sim::World::attach(params, error);
    if (!world.attached()) return nullptr;
    RenderOptions look;
    double supersample = look.supersample;
    if (!read_number(params, "camera.noise", look.noise_sigma, error, 0) ||
        !read_number(params, "camera.supersample", supersample, error, 1)) {
      return nullptr;
    }
    look.supersample = static_cast<int>(supersample);
    const std::string empty = get("sim.empty_table", "false");
    if (empty != "true" && empty != "false") {
      error = "`sim.empty_table` must be true or false, not '" + empty + "'";
      return nullptr;
    }
    return std::make_unique<SimCamera>(std::move(world), calibration, look, empty == "true");
  }
  if (source.rfind("dir:", 0) == 0 && source.size() > 4) {
    std::filesystem::path folder = source.substr(4);
    if (folder.is_relative()) folder = std::filesystem::path(get("config_dir", ".")) / folder;
    if (!std::filesystem::is_directory(folder)) {
      error = "`source`: " + folder.string() + " is no folder";
      return nullptr;
    }
    return std::make_unique<DirectorySource>(folder);
  }
  if (source.rfind("capture:", 0) == 0 && source.size() > 8) return std::make_unique<CaptureSource>(source.substr(8));
  error = "`source` must be sim, dir:PATH or capture:N|URL, not '" + source + "'";
  return nullptr;
}

}  // namespace cellnet::vision
