// The timer device: serves timed waiting places (paper Fig. 2: "after the interval the end signal is sent
// by the timer"). Command `wait` with parameter `interval` (seconds, on the cell's clock).
#include <cstdlib>
#include <optional>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace {

class TimerDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    if (auto it = params.find("default_interval"); it != params.end()) {
      auto v = parse_seconds(it->second);
      if (!v) {
        error = "default_interval must be a number of seconds >= 0, not '" + it->second + "'";
        return false;
      }
      default_interval_ = *v;
    }
    return true;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    double interval = default_interval_;
    if (auto it = command.params.find("interval"); it != command.params.end()) {
      auto v = parse_seconds(it->second);
      if (!v) {
        failed(command.seq, "interval must be a number of seconds >= 0, not '" + it->second + "'");
        return CELLNET_OK;
      }
      interval = *v;
    }
    running_ = command.seq;
    due_ = host().now() + interval;
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    if (running_ != 0 && now >= due_) {
      const auto seq = running_;
      running_ = 0;
      done(seq);
    }
    return CELLNET_OK;
  }

  void stop() override {
    // A stopped wait did not run to its end: the net sees failed:PLACE, never a late done.
    if (running_ == 0) return;
    const auto seq = running_;
    running_ = 0;
    failed(seq, "stopped");
  }

 private:
  static std::optional<double> parse_seconds(const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !(v >= 0)) return std::nullopt;
    return v;
  }

  double default_interval_ = 1.0;
  std::uint64_t running_ = 0;
  double due_ = 0;
};

}  // namespace

CELLNET_REGISTER_DEVICE(TimerDevice, "timer")
