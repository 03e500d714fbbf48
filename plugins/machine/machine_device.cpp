// The machine device: a machine's digital I/O as a cellnet device (paper Fig. 3: the lathe that chucks
// and machines the part the robot brings). A command is a sequence of output writes and input waits; its
// end status is the moment the last wait is met. Every input is raised as the signal DEVICE.INPUT
// whenever it changes, so nets use them as gates (`feeder.part_ready`).
//
// Its parameters (model, command.NAME, wait_limit_s, sim.*) are the table in parameters() below.
#include <algorithm>
#include <map>
#include <memory>
#include <span>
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

class MachineDevice final : public plugin::Device {
 public:
  using Device::Device;

  static std::span<const plugin::ParamSpec> parameters() {
    using plugin::ParamType;
    static const plugin::ParamSpec table[] = {
        {.name = "model", .type = ParamType::CHOICE, .default_value = "lathe",
         .help = "what the simulation backend emulates", .choices = "lathe|feeder"},
        {.name = "command.*", .type = ParamType::STRING,
         .help = "command.NAME: \"SEQUENCE\", e.g. \"chuck_close=1; wait chuck_closed\" (adds to the model's commands)"},
        {.name = "wait_limit_s", .type = ParamType::SECONDS, .default_value = "30",
         .help = "a wait not met within this many cell seconds fails the command"},
        {.name = "sim.chuck_s", .type = ParamType::SECONDS, .default_value = "0.5", .help = "the simulated lathe's jaw time"},
        {.name = "sim.cycle_s", .type = ParamType::SECONDS, .default_value = "8", .help = "the simulated lathe's cycle time"},
    };
    return table;
  }

  bool configure(const plugin::Params& params, std::string& error) override {
    const auto values = plugin::read_params(parameters(), params, error);
    if (!values) return false;
    if (const auto backend = params.find("backend"); backend != params.end() && backend->second != "sim") {
      error = "the machine device has no real I/O backend in this build: implement cellnet::machine::DigitalIo "
              "(plugins/machine/digital_io.hpp) for your fieldbus";
      return false;
    }
    const std::string& model = values->text("model");
    std::map<std::string, std::string> texts;
    sim::World world = sim::World::attach(params, error);
    if (!world.attached()) return false;
    if (model == "lathe") {
      io_ = std::make_unique<SimLathe>(std::move(world), LatheTimes{values->number("sim.chuck_s"), values->number("sim.cycle_s")});
      texts = lathe_commands();
    } else {
      io_ = std::make_unique<SimFeeder>(std::move(world));
    }
    wait_limit_s_ = values->number("wait_limit_s");
    for (const auto& command : values->members("command.*")) texts[command] = values->text("command." + command);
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
  double wait_limit_s_ = 0;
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
