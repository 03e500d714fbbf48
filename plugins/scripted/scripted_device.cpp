// The scripted device: stands in for a device that does not exist yet, so a net can run under
// `cellnet run` before its hardware or simulator is written. Every command ends after a set duration;
// chosen commands fail; signals rise at set times. Parameters (all optional):
//   duration: 1.0            seconds every command takes
//   duration.GRASP: 2.5      ... one command name
//   fail.GRASP: 3            the 3rd GRASP fails (failed:PLACE), the others end well
//   set.part_present: 4.0    raises DEVICE.part_present 4 s (cell clock) after the device starts
//   log_commands: true       logs a line for each command it starts (how tests see a command run once)
#include <map>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace {

class ScriptedDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    for (const auto& [key, value] : params) {
      const bool timed = key == "duration" || key.rfind("duration.", 0) == 0 || key.rfind("set.", 0) == 0;
      if (timed) {
        auto seconds = cellnet::plugin::parse_seconds(value);
        if (!seconds) {
          error = key + " must be a number of seconds >= 0, not '" + value + "'";
          return false;
        }
        if (key == "duration") {
          default_duration_ = *seconds;
        } else if (key.rfind("duration.", 0) == 0) {
          durations_[key.substr(9)] = *seconds;
        } else {
          pending_signals_[key.substr(4)] = *seconds;
        }
      } else if (key == "log_commands") {
        if (value != "true" && value != "false") {
          error = "log_commands must be true or false, not '" + value + "'";
          return false;
        }
        log_commands_ = value == "true";
      } else if (key.rfind("fail.", 0) == 0) {
        char* end = nullptr;
        const unsigned long nth = std::strtoul(value.c_str(), &end, 10);
        if (end == value.c_str() || *end != '\0' || nth == 0) {
          error = key + " must name an occurrence (1, 2, ...), not '" + value + "'";
          return false;
        }
        failures_[key.substr(5)] = nth;
      }
    }
    return true;
  }

  cellnet_result activate() override {
    started_ = host().now();
    return CELLNET_OK;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    if (log_commands_) {
      host().log(1, "starts " + command.command + " (command " + std::to_string(command.seq) + ", place " +
                        command.place + ")");
    }
    const auto it = durations_.find(command.command);
    fails_ = ++counts_[command.command] == failures_[command.command];
    pending_.start(command.seq, host().now() + (it == durations_.end() ? default_duration_ : it->second));
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    for (auto it = pending_signals_.begin(); it != pending_signals_.end();) {
      if (now - started_ >= it->second) {
        host().signal(it->first, 1);
        it = pending_signals_.erase(it);
      } else {
        ++it;
      }
    }
    if (const auto seq = pending_.take_due(now)) {
      if (fails_) {
        failed(seq, "scripted failure");
      } else {
        done(seq);
      }
    }
    return CELLNET_OK;
  }

  void stop() override {
    if (const auto seq = pending_.cancel()) failed(seq, "stopped");
  }

 private:
  double default_duration_ = 1.0;
  std::map<std::string, double> durations_;
  std::map<std::string, unsigned long> failures_;
  std::map<std::string, unsigned long> counts_;
  std::map<std::string, double> pending_signals_;
  double started_ = 0;
  cellnet::plugin::TimedCommand pending_;
  bool fails_ = false;
  bool log_commands_ = false;
};

}  // namespace

CELLNET_REGISTER_DEVICE(ScriptedDevice, "scripted")
