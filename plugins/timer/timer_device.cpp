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
      auto v = cellnet::plugin::parse_seconds(it->second);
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
      auto v = cellnet::plugin::parse_seconds(it->second);
      if (!v) {
        failed(command.seq, "interval must be a number of seconds >= 0, not '" + it->second + "'");
        return CELLNET_OK;
      }
      interval = *v;
    }
    pending_.start(command.seq, host().now() + interval);
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    if (const auto seq = pending_.take_due(now)) done(seq);
    return CELLNET_OK;
  }

  void stop() override {
    // A stopped wait did not run to its end: the net sees failed:PLACE, never a late done.
    if (const auto seq = pending_.cancel()) failed(seq, "stopped");
  }

 private:
  double default_interval_ = 1.0;
  cellnet::plugin::TimedCommand pending_;
};

}  // namespace

CELLNET_REGISTER_DEVICE(TimerDevice, "timer")
