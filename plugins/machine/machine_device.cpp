// The machine device: a machine's digital I/O as a cellnet device (paper Fig. 3: the lathe that chucks
// and machines the part the robot brings). A command is a sequence of output writes and input waits; its
// end status is the moment the last wait is met. Every input is raised as the signal DEVICE.INPUT
// whenever it changes, so nets use them as gates (`feeder.part_ready`).
//
// Parameters:
//   model: lathe | feeder       what the simulation backend emulates (backend sim; default lathe)
//   command.NAME: "SEQUENCE"    a command of this device, e.g. "chuck_close=1; wait chuck_closed"
//                               (adds to or replaces the model's own commands)
//   wait_limit_s: 30            a wait not met within this many cell seconds fails the command
//   sim.chuck_s: 0.5, sim.cycle_s: 8    the simulated lathe's jaw and cycle times
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/plugin/device.hpp"
#include "digital_io.hpp"
#include "io_sequence.hpp"
#include "sim_feeder.hpp"
#include "sim_lathe.hpp"

namespace cellnet::machine {
namespace {

/// The lathe's commands as its builder's interface description would list them.
const std::map<std::string, std::string>& lathe_commands() {
  static const std::map<std::string, std::string> commands{
      {"CHUCK", "chuck_close=1; wait chuck_closed"},
      {"UNCHUCK", "chuck_close=0; wait chuck_open"},
      // Machine, then open the chuck: the lathe is idle with an open chuck again (Fig. 3 "Lathe idle").
      {"RUN", "cycle_start=1; wait cycle_done; cycle_start=0; chuck_close=0; wait chuck_open"},
  };
  return commands;
}

bool read_seconds(const plugin::Params& params, const std::string& key, double& value, std::string& error) {
  const auto it = params.find(key);
  if (it == params.end()) return true;
  const auto seconds = plugin::parse_seconds(it->second);
  if (!seconds) {
    error = "`" + key + "` must be a number of seconds >= 0, not '" + it->second + "'";
    return false;
  }
  value = *seconds;
  return true;
}

class MachineDevice final : public plugin::Device {
 public:
  using Device::Device;

  bool configure(const plugin::Params& params, std::string& error) override {
    const auto get = [&](const std::string& key, const std::string& fallback) {
      const auto it = params.find(key);
      return it == params.end() ? fallback : it->second;
    };
    if (get("backend", "sim") != "sim") {
      error = "the machine device has no real I/O backend in this build: implement cellnet::machine::DigitalIo "
              "(plugins/machine/digital_io.hpp) for your fieldbus";
      return false;
    }
    const std::string model = get("model", "lathe");
    std::map<std::string, std::string> texts;
    if (model == "lathe") {
      LatheTimes times;
      if (!read_seconds(params, "sim.chuck_s", times.chuck_s, error) ||
          !read_seconds(params, "sim.cycle_s", times.cycle_s, error)) {
        return false;
      }
      sim::World world = sim::World::attach(params, error);
      if (!world.attached()) return false;
      io_ = std::make_unique<SimLathe>(std::move(world), times);
      texts = lathe_commands();
    } else if (model == "feeder") {
      sim::World world = sim::World::attach(params, error);
      if (!world.attached()) return false;
      io_ = std::make_unique<SimFeeder>(std::move(world));
    } else {
      error = "`model` must be lathe or feeder, not '" + model + "'";
      return false;
    }
    if (!read_seconds(params, "wait_limit_s", wait_limit_s_, error)) return false;
    for (const auto& [key, value] : params) {
      if (key.rfind("command.", 0) == 0 && key.size() > 8) texts[key.substr(8)] = value;
    }
    for (const auto& [command, text] : texts) {
      std::string why;
      auto steps = parse_io_sequence(text, why);
      if (!steps) {
        error = "command " + command + ": " + why;
        return false;
      }
      for (const auto& step : *steps) {
        const bool known = step.kind == IoStep::Kind::WAIT ? io_->input(step.signal).has_value()
                                                           : is_output(step.signal);
        if (!known) {
          error = "command " + command + ": the " + model + " has no " +
                  (step.kind == IoStep::Kind::WAIT ? "input" : "output") + " '" + step.signal + "'";
          return false;
        }
      }
      commands_[command] = std::move(*steps);
    }
    return true;
  }

  cellnet_result start(const plugin::Command& command) override {
    const auto it = commands_.find(command.command);
    if (it == commands_.end()) {
      std::string known;
      for (const auto& [name, steps] : commands_) known += (known.empty() ? "" : ", ") + name;
      failed(command.seq, "unknown command '" + command.command + "' (this machine knows: " +
                              (known.empty() ? "none" : known) + ")");
      return CELLNET_OK;
    }
    if (running_ != 0) failed(running_, "superseded by " + command.command);
    running_ = command.seq;
    running_name_ = command.command;
    steps_ = &it->second;
    next_step_ = 0;
    step_started_ = host().now();
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    io_->step(now);
    if (running_ != 0) advance(now);
    publish_inputs();
    if (finished_ != 0) {
      // After the inputs, so the net sees the machine's state that ended the command with its end status.
      done(std::exchange(finished_, 0));
    }
    return CELLNET_OK;
  }

  void stop() override {
    if (running_ != 0) failed(std::exchange(running_, 0), "stopped");
  }

 private:
  [[nodiscard]] bool is_output(const std::string& name) const {
    const auto names = io_->outputs();
    return std::find(names.begin(), names.end(), name) != names.end();
  }

  void advance(double now) {
    while (next_step_ < steps_->size()) {
      const IoStep& s = (*steps_)[next_step_];
      if (s.kind == IoStep::Kind::SET) {
        io_->set_output(s.signal, s.value);
      } else if (io_->input(s.signal) != s.value) {
        if (now - step_started_ > wait_limit_s_) {
          failed(std::exchange(running_, 0), running_name_ + ": input " + s.signal + " did not become " +
                                                 (s.value ? "1" : "0") + " within " + std::to_string(wait_limit_s_) + " s");
        }
        return;
      }
      ++next_step_;
      step_started_ = now;
    }
    finished_ = std::exchange(running_, 0);
  }

  void publish_inputs() {
    for (const auto& name : io_->inputs()) {
      const bool value = io_->input(name).value_or(false);
      const auto it = published_.find(name);
      if (it != published_.end() && it->second == value) continue;
      published_[name] = value;
      host().signal(name, value ? 1 : 0);
    }
  }

  std::unique_ptr<DigitalIo> io_;
  std::map<std::string, std::vector<IoStep>> commands_;
  double wait_limit_s_ = 30;
  std::uint64_t running_ = 0;
  std::uint64_t finished_ = 0;
  std::string running_name_;
  const std::vector<IoStep>* steps_ = nullptr;
  std::size_t next_step_ = 0;
  double step_started_ = 0;
  std::map<std::string, bool> published_;
};

}  // namespace
}  // namespace cellnet::machine

CELLNET_REGISTER_DEVICE(cellnet::machine::MachineDevice, "machine")
