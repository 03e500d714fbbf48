// SPDX-License-Identifier: Apache-2.0
// The vision device (paper section 4): on IDENTIFY it takes a frame, finds every part on the station
// table, raises `parts_present` (1 or 0) and writes the pose of the part the arm should take next into the
// shared variable `part_pose` = [x_mm, y_mm, angle_deg, part_id] (table frame), then reports done. The
// next part is the one nearest the pick reference point `pick.x_mm`, `pick.y_mm` (default the table's
// origin corner): the arm's shortest reach, and a rule that does not need part ids, which a camera does
// not know. A camera that gives no frame fails the command (`failed:PLACE`).
// On INSPECT (paper Fig. 7, the sensing module's gate) it takes a frame the same way, measures the part nearest the
// pick point and raises `part_ok` (1 or 0): 1 when a part is seen and its length and width are within
// `inspect.tolerance_mm` of `inspect.length_mm` and `inspect.width_mm` (a nominal of 0 is not checked).
#include <chrono>
#include <cmath>
#include <future>
#include <utility>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "camera_calibration.hpp"
#include "cellnet/plugin/device.hpp"
#include "cellnet/vision/part_detector.hpp"
#include "frame_source.hpp"

namespace cellnet::vision {
namespace {

using plugin::ParamSpec;
using plugin::ParamType;

/// The camera's calibration, the detector's options, the pick point and the time an IDENTIFY takes.
constexpr ParamSpec VISION_PARAMS[] = {
    {.name = "camera.px_per_mm", .type = ParamType::NUMBER, .default_value = "2", .help = "image pixels per table mm",
     .min = 0.01},
    {.name = "camera.origin_x_px", .type = ParamType::NUMBER, .default_value = "-0.5",
     .help = "image x of the table's origin corner"},
    {.name = "camera.origin_y_px", .type = ParamType::NUMBER, .default_value = "-0.5",
     .help = "image y of the table's origin corner"},
    {.name = "detector.threshold", .type = ParamType::NUMBER,
     .help = "fixed grey level 0..255 (default: Otsu's threshold of each frame)", .min = 0},
    {.name = "detector.min_area_px", .type = ParamType::NUMBER, .default_value = "50",
     .help = "blobs smaller than this are ignored", .min = 0},
    {.name = "detector.min_contrast", .type = ParamType::NUMBER, .default_value = "25",
     .help = "grey levels between the parts and the table below which a frame shows no parts", .min = 0},
    {.name = "detector.polarity", .type = ParamType::CHOICE, .default_value = "auto",
     .help = "whether parts are brighter or darker than the table", .choices = "auto|bright|dark"},
    {.name = "pick.x_mm", .type = ParamType::NUMBER, .default_value = "0", .help = "the pick reference point's x"},
    {.name = "pick.y_mm", .type = ParamType::NUMBER, .default_value = "0", .help = "the pick reference point's y"},
    {.name = "identify_s", .type = ParamType::SECONDS, .default_value = "0.2",
     .help = "cell seconds an IDENTIFY or INSPECT waits before it takes its frame"},
    {.name = "inspect.length_mm", .type = ParamType::NUMBER, .default_value = "0",
     .help = "INSPECT: the part's nominal length (long edge); 0: not checked", .min = 0},
    {.name = "inspect.width_mm", .type = ParamType::NUMBER, .default_value = "0",
     .help = "INSPECT: the part's nominal width (short edge); 0: not checked", .min = 0},
    {.name = "inspect.tolerance_mm", .type = ParamType::NUMBER, .default_value = "2",
     .help = "INSPECT: how far a measured edge may be from its nominal", .min = 0},
};

class VisionDevice final : public plugin::Device {
 public:
  using Device::Device;

  static std::span<const ParamSpec> parameters() {
    static const auto table = plugin::join_params({VISION_PARAMS, frame_source_parameters()});
    return table;
  }

  bool configure(const plugin::Params& params, std::string& error) override {
    const auto values = plugin::read_params(parameters(), params, error);
    if (!values) return false;
    calibration_ = CameraCalibration{values->number("camera.px_per_mm"), values->number("camera.origin_x_px"),
                                     values->number("camera.origin_y_px")};
    if (values->has("detector.threshold")) detector_.threshold = values->number("detector.threshold");
    detector_.min_area_px = values->number("detector.min_area_px");
    detector_.min_contrast = values->number("detector.min_contrast");
    const std::string& polarity = values->text("detector.polarity");
    detector_.polarity = polarity == "bright" ? Polarity::BRIGHT : polarity == "dark" ? Polarity::DARK : Polarity::AUTO;
    pick_x_mm_ = values->number("pick.x_mm");
    pick_y_mm_ = values->number("pick.y_mm");
    identify_s_ = values->number("identify_s");
    nominal_length_mm_ = values->number("inspect.length_mm");
    nominal_width_mm_ = values->number("inspect.width_mm");
    tolerance_mm_ = values->number("inspect.tolerance_mm");
    source_ = make_frame_source(params, *values, calibration_, error);
    return source_ != nullptr;
  }

  cellnet_result start(const plugin::Command& command) override {
    if (command.command != "IDENTIFY" && command.command != "INSPECT") {
      failed(command.seq, "unknown command '" + command.command + "' (the vision device knows: IDENTIFY, INSPECT)");
      return CELLNET_OK;
    }
    if (const auto stale = pending_.cancel()) failed(stale, "superseded by a new " + command.command);
    if (const auto stale = std::exchange(looking_seq_, 0)) failed(stale, "superseded by a new " + command.command);
    inspecting_ = command.command == "INSPECT";
    pending_.start(command.seq, host().now() + identify_s_);
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    if (const auto seq = pending_.take_due(now)) {
      // Grabbing and detecting take tens of milliseconds: off the device's thread, so its heartbeat and
      // its other steps go on meanwhile. The source is used by one look at a time.
      looking_seq_ = seq;
      look_ = std::async(std::launch::async, [this] { return look(); });
    }
    if (looking_seq_ != 0 && look_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      if (inspecting_) {
        inspect(std::exchange(looking_seq_, 0), look_.get());
      } else {
        publish(std::exchange(looking_seq_, 0), look_.get());
      }
    }
    return CELLNET_OK;
  }

  void stop() override {
    if (const auto seq = pending_.cancel()) failed(seq, "stopped");
    // A look under way finishes on its own; its result is dropped.
    if (const auto seq = std::exchange(looking_seq_, 0)) failed(seq, "stopped");
  }

  ~VisionDevice() override {
    if (look_.valid()) look_.wait();
  }

 private:
  struct Look {
    bool grabbed = false;
    std::string error;
    PartDetections parts;
  };

  Look look() {
    Look result;
    cv::Mat frame;
    result.grabbed = source_->grab(frame, result.error);
    if (result.grabbed) {
      result.parts = detect_parts(frame, detector_);
      // What the camera sees, in table mm, for whoever draws the station (the live page): once per look.
      host().sample("view_min", {calibration_.x_mm(0), calibration_.y_mm(0)});
      host().sample("view_max", {calibration_.x_mm(frame.cols), calibration_.y_mm(frame.rows)});
    }
    return result;
  }

  /// The part nearest the pick point (each detection recorded as a sample), or nullptr when none is seen.
  const PartDetection* nearest_part(const PartDetections& parts) {
    host().sample("parts", {static_cast<double>(parts.size())});
    const PartDetection* next = nullptr;
    double next_distance = 0;
    for (const auto& p : parts) {
      const double x = calibration_.x_mm(p.x_px);
      const double y = calibration_.y_mm(p.y_px);
      host().sample("detection", {x, y, p.angle_deg, p.length_px / calibration_.px_per_mm,
                                  p.width_px / calibration_.px_per_mm});
      const double distance = std::hypot(x - pick_x_mm_, y - pick_y_mm_);
      if (next == nullptr || distance < next_distance) {
        next = &p;
        next_distance = distance;
      }
    }
    return next;
  }

  /// False (the command failed) when the camera gave no frame.
  bool grabbed(std::uint64_t seq, const Look& result) {
    if (result.grabbed) return true;
    host().log(2, result.error);
    failed(seq, "camera: " + result.error);
    return false;
  }

  void inspect(std::uint64_t seq, const Look& result) {
    if (!grabbed(seq, result)) return;
    const PartDetection* part = nearest_part(result.parts);
    bool ok = part != nullptr;
    std::string text = "inspected: no part in view";
    if (part != nullptr) {
      const double length = part->length_px / calibration_.px_per_mm;
      const double width = part->width_px / calibration_.px_per_mm;
      const auto within = [this](double measured, double nominal) {
        return nominal <= 0 || std::abs(measured - nominal) <= tolerance_mm_;
      };
      ok = within(length, nominal_length_mm_) && within(width, nominal_width_mm_);
      host().sample("inspection", {length, width, ok ? 1.0 : 0.0});
      char line[160];
      std::snprintf(line, sizeof line, "inspected: part %.1f x %.1f mm (nominal %.1f x %.1f, tolerance %.1f): %s",
                    length, width, nominal_length_mm_, nominal_width_mm_, tolerance_mm_, ok ? "ok" : "not ok");
      text = line;
    }
    host().log(1, text);
    // The gates go out before the status, so the net sees them when it tests the place's output transitions.
    host().signal("parts_present", part != nullptr ? 1 : 0);
    host().signal("part_ok", ok ? 1 : 0);
    done(seq);
  }

  void publish(std::uint64_t seq, const Look& result) {
    if (!grabbed(seq, result)) return;
    const PartDetections& parts = result.parts;
    const PartDetection* next = nearest_part(parts);
    std::string next_text;
    if (next != nullptr) {
      const double x = calibration_.x_mm(next->x_px);
      const double y = calibration_.y_mm(next->y_px);
      const double pose[4] = {x, y, next->angle_deg, static_cast<double>(source_->part_id_at(x, y))};
      host().sample("part_pose", {pose[0], pose[1], pose[2], pose[3]});
      char text[128];
      std::snprintf(text, sizeof text, "; part_pose %.3f %.3f %.3f %.0f", pose[0], pose[1], pose[2], pose[3]);
      next_text = text;
      // Without the shared variable (the net declares none, or this build has none yet) the pose still
      // goes to the trace as a sample; say so once rather than fail every IDENTIFY.
      if (!host().write("part_pose", pose, 4) && !write_refusal_logged_) {
        write_refusal_logged_ = true;
        host().log(2, "the shared variable part_pose was not written (not declared by the net, or "
                               "not held by this device); the pose goes to the trace only");
      }
    }
    host().log(1, "identified " + std::to_string(parts.size()) + " parts" + next_text);
    host().signal("parts_present", parts.empty() ? 0 : 1);
    done(seq);
  }

  CameraCalibration calibration_;
  DetectorOptions detector_;
  double pick_x_mm_ = 0;
  double pick_y_mm_ = 0;
  double identify_s_ = 0.2;
  double nominal_length_mm_ = 0;
  double nominal_width_mm_ = 0;
  double tolerance_mm_ = 2;
  bool inspecting_ = false;  ///< the command under way is an INSPECT
  std::unique_ptr<FrameSource> source_;
  plugin::TimedCommand pending_;
  std::future<Look> look_;
  std::uint64_t looking_seq_ = 0;
  bool write_refusal_logged_ = false;
};

}  // namespace
}  // namespace cellnet::vision

CELLNET_REGISTER_DEVICE(cellnet::vision::VisionDevice, "vision")
