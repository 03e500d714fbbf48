// SPDX-License-Identifier: Apache-2.0
// The timer device: serves timed waiting places (paper Fig. 2: "after the interval the end signal is sent
// by the timer"). Command `wait` with parameter `interval` (seconds, on the cell's clock).
#include <span>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace {

using cellnet::plugin::ParamSpec;
using cellnet::plugin::ParamType;

/// The command parameter `interval` of `wait`.
const ParamSpec INTERVAL{.name = "interval", .type = ParamType::SECONDS, .help = "how long this wait lasts"};

class TimerDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const ParamSpec> parameters() {
    static const ParamSpec table[] = {
        {.name = "default_interval", .type = ParamType::SECONDS, .default_value = "1",
         .help = "how long a wait lasts whose command gives no interval"},
    };
    return table;
  }

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    default_interval_ = values->number("default_interval");
    return true;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    double interval = default_interval_;
    if (auto it = command.params.find("interval"); it != command.params.end()) {
      std::string why;
      const auto v = cellnet::plugin::parse_value(INTERVAL, it->first, it->second, why);
      if (!v) {
        failed(command.seq, why);
        return CELLNET_OK;
      }
      interval = v->number;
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
