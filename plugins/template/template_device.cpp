// SPDX-License-Identifier: Apache-2.0
// A template device plugin: copy this folder, rename the class and the kind, and fill in start() and step().
//
// It serves one command, `run`, which ends after the parameter `duration` seconds (default: the device
// parameter `default_duration`, 1 s), and raises the signal DEVICE.busy while it runs, so a net can use
// `permissive: [NAME.busy]` or `inhibitive: [NAME.busy]`.
#include <span>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace {

using cellnet::plugin::ParamSpec;
using cellnet::plugin::ParamType;

// A parameter of the command `run` (a command's parameters come from the net's place).
const ParamSpec DURATION{.name = "duration", .type = ParamType::SECONDS, .help = "how long this run lasts"};

class TemplateDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  // The device's parameters, declared once: the host refuses a misspelt or ill-typed one in a cell file (with
  // its line) before the cell starts, and `cellnet device --plugin template --describe` lists them.
  static std::span<const ParamSpec> parameters() {
    static const ParamSpec table[] = {
        {.name = "default_duration", .type = ParamType::SECONDS, .default_value = "1",
         .help = "how long a run lasts whose command gives no duration"},
    };
    return table;
  }

  // Called once with the `params:` of the device in the cell configuration (plus `backend` and `world.*`).
  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    default_duration_ = values->number("default_duration");
    return true;
  }

  // A token entered an action place bound to this device: start the work, never block.
  cellnet_result start(const cellnet::plugin::Command& command) override {
    if (command.command != "run") {
      failed(command.seq, "unknown command '" + command.command + "' (this device knows: run)");
      return CELLNET_OK;
    }
    double duration = default_duration_;
    if (auto it = command.params.find("duration"); it != command.params.end()) {
      std::string why;
      const auto seconds = cellnet::plugin::parse_value(DURATION, it->first, it->second, why);
      if (!seconds) {
        failed(command.seq, why);
        return CELLNET_OK;
      }
      duration = seconds->number;
    }
    pending_.start(command.seq, host().now() + duration);
    host().signal("busy", 1);
    return CELLNET_OK;
  }

  // Called cyclically on the device's thread: advance the work, report the end.
  cellnet_result step(double now) override {
    if (const auto seq = pending_.take_due(now)) {
      host().signal("busy", 0);
      done(seq);  // the place's output transition may fire now
    }
    return CELLNET_OK;
  }

  // Emergency stop or alarm handling: stop at once; the unfinished command fails.
  void stop() override {
    if (const auto seq = pending_.cancel()) {
      host().signal("busy", 0);
      failed(seq, "stopped");
    }
  }

 private:
  double default_duration_ = 1.0;
  cellnet::plugin::TimedCommand pending_;  // the running command and when it is due
};

}  // namespace

CELLNET_REGISTER_DEVICE(TemplateDevice, "template")
