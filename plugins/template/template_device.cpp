// A template device plugin: copy this folder, rename the class and the kind, and fill in start() and step().
//
// It serves one command, `run`, which ends after the parameter `duration` seconds (default: the device
// parameter `default_duration`, 1 s), and raises the signal DEVICE.busy while it runs, so a net can use
// `permissive: [NAME.busy]` or `inhibitive: [NAME.busy]`.
#include <cstdlib>
#include <optional>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace {

class TemplateDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  // Called once with the `params:` of the device in the cell configuration (plus `backend` and `world.*`).
  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    if (auto it = params.find("default_duration"); it != params.end()) {
      auto seconds = cellnet::plugin::parse_seconds(it->second);
      if (!seconds) {
        error = "default_duration must be a number of seconds >= 0, not '" + it->second + "'";
        return false;
      }
      default_duration_ = *seconds;
    }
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
      auto seconds = cellnet::plugin::parse_seconds(it->second);
      if (!seconds) {
        failed(command.seq, "duration must be a number of seconds >= 0");
        return CELLNET_OK;
      }
      duration = *seconds;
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
