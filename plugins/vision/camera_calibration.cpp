#include "camera_calibration.hpp"

#include <cmath>
#include <cstdlib>

namespace cellnet::vision {

bool read_number(const plugin::Params& params, const std::string& key, double& value, std::string& error,
                 double minimum) {
  const auto it = params.find(key);
  if (it == params.end()) return true;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || end != it->second.c_str() + it->second.size() || !std::isfinite(v) || v < minimum) {
    error = "`" + key + "` must be a number" + (minimum > -1e300 ? " >= " + std::to_string(minimum) : "") +
            ", not '" + it->second + "'";
    return false;
  }
  value = v;
  return true;
}

bool read_calibration(const plugin::Params& params, CameraCalibration& calibration, std::string& error) {
  if (!read_number(params, "camera.px_per_mm", calibration.px_per_mm, error, 0.01) ||
      !read_number(params, "camera.origin_x_px", calibration.origin_x_px, error) ||
      !read_number(params, "camera.origin_y_px", calibration.origin_y_px, error)) {
    return false;
  }
  return true;
}

}  // namespace cellnet::vision
