// SPDX-License-Identifier: Apache-2.0
// The machine device: a machine's digital I/O as a cellnet device (paper Fig. 3: the lathe that chucks
// and machines the part the robot brings). A command is a sequence of output writes and input waits; its
// end status is the moment the last wait is met. Every input is raised as the signal DEVICE.INPUT
// whenever it changes, so nets use them as gates (`feeder.part_ready`).
//
// Two backends, chosen by `io`: `sim` (the simulated lathe or feeder of `model`) and `modbus` (a machine's
// controller over Modbus TCP, its coils, discrete inputs and registers mapped by `map.NAME`). Over Modbus a
// lost link or an exception response fails the running command with the Modbus error text and raises
// DEVICE.link_lost (back to 0 once the link is up again); registers are recorded as samples.
//
// Its parameters are the table in parameters() below.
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
#include "modbus_io.hpp"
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
        {.name = "io", .type = ParamType::CHOICE,
         .help = "the I/O backend: sim (the simulated model) or modbus (default: sim with backend sim, modbus otherwise)",
         .choices = "sim|modbus"},
        {.name = "model", .type = ParamType::CHOICE, .default_value = "lathe",
         .help = "what the simulation backend emulates; with io modbus, given: its commands over the mapped I/O",
         .choices = "lathe|feeder"},
        {.name = "command.*", .type = ParamType::STRING,
         .help = "command.NAME: \"SEQUENCE\", e.g. \"chuck_close=1; wait chuck_closed\" (adds to the model's commands)"},
        {.name = "map.*", .type = ParamType::STRING,
         .help = "io modbus: map.NAME: \"coil N\" (output), \"input N\" (discrete input), \"holding N\" or "
                 "\"register N\" (sampled), 0-based protocol addresses"},
        {.name = "modbus.host", .type = ParamType::STRING, .default_value = "127.0.0.1",
         .help = "io modbus: the server's address or host name"},
        {.name = "modbus.port", .type = ParamType::INTEGER, .default_value = "502", .help = "io modbus: the server's TCP port",
         .min = 1, .max = 65535},
        {.name = "modbus.unit", .type = ParamType::INTEGER, .default_value = "1", .help = "io modbus: the unit id requests carry",
         .min = 0, .max = 255},
        {.name = "modbus.poll_s", .type = ParamType::SECONDS, .default_value = "0.05",
         .help = "io modbus: period of reading the inputs and registers (wall seconds)", .min = 0.001},
        {.name = "modbus.timeout_s", .type = ParamType::SECONDS, .default_value = "0.5",
         .help = "io modbus: connect and response timeout", .min = 0.001, .max = 60},
        {.name = "modbus.backoff_s", .type = ParamType::SECONDS, .default_value = "0.1",
         .help = "io modbus: first wait before reconnecting, doubled after each failed attempt", .min = 0.001},
        {.name = "modbus.backoff_max_s", .type = ParamType::SECONDS, .default_value = "5",
         .help = "io modbus: longest wait between reconnection attempts", .min = 0.001},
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
    const auto backend = params.find("backend");
    const bool simulated = backend == params.end() || backend->second == "sim";
    const std::string io = values->has("io") ? values->text("io") : simulated ? "sim" : "modbus";
    const std::string& model = values->text("model");
    std::map<std::string, std::string> texts;
    if (io == "modbus") {
      if (!configure_modbus(*values, error)) return false;
      // Over a fieldbus the model's commands are offered only when asked for: other machines have other I/O.
      if (params.count("model") != 0 && model == "lathe") texts = lathe_commands();
      what_ = "machine";
    } else {
      if (!simulated) {
        error = "parameter 'io': io sim is the simulated station, and this device's backend is real: reach the machine "
                "with io: modbus";
        return false;
      }
      if (!values->members("map.*").empty()) {
        error = "parameter 'map." + values->members("map.*").front() + "': an I/O mapping needs io: modbus";
        return false;
      }
      sim::World world = sim::World::attach(params, error);
      if (!world.attached()) return false;
      if (model == "lathe") {
        io_ = std::make_unique<SimLathe>(std::move(world), LatheTimes{values->number("sim.chuck_s"), values->number("sim.cycle_s")});
        texts = lathe_commands();
      } else {
        io_ = std::make_unique<SimFeeder>(std::move(world));
      }
      what_ = model;
    }
    wait_limit_s_ = values->number("wait_limit_s");
    std::map<std::string, std::string> keys;
    for (const auto& command : values->members("command.*")) {
      texts[command] = values->text("command." + command);
      keys[command] = "parameter 'command." + command + "': ";
    }
    for (const auto& [command, text] : texts) {
      // A command of the cell file is named by its key (the refusal then points at its line), the model's by name.
      const std::string where = keys.count(command) != 0 ? keys[command] : "command " + command + ": ";
      std::string why;
      auto steps = parse_io_sequence(text, why);
      if (!steps) {
        error = where + why;
        return false;
      }
      for (const auto& step : *steps) {
        const bool wait = step.kind == IoStep::Kind::WAIT;
        const bool known = wait ? io_->input(step.signal).has_value() : is_output(step.signal);
        if (!known) {
          error = where + "the " + what_ + " has no " + (wait ? "input" : "output") + " '" + step.signal + "'";
          if (modbus_ != nullptr) error += std::string(" (map it: map.") + step.signal + ": \"" + (wait ? "input" : "coil") + " N\")";
          return false;
        }
      }
      commands_[command] = std::move(*steps);
    }
    return true;
  }

  cellnet_result activate() override {
    if (modbus_ != nullptr) {
      // Waits for the first connection attempt, so the cell starts with the machine's inputs known (or the
      // link known down); step() says which.
      modbus_->start();
    }
    return CELLNET_OK;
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
    if (modbus_ != nullptr) {
      const LinkState link = modbus_->link();
      if (!link.up) {
        running_ = 0;
        fail(command.seq, command.command + ": the Modbus link is down: " + link.error);
        return CELLNET_OK;
      }
    }
    running_ = command.seq;
    running_name_ = command.command;
    steps_ = &it->second;
    next_step_ = 0;
    step_started_ = host().now();
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    io_->step(now);
    if (modbus_ != nullptr) watch_link();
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
  bool configure_modbus(const plugin::ParamValues& values, std::string& error) {
    std::map<std::string, ModbusPoint> points;
    for (const auto& name : values.members("map.*")) {
      std::string why;
      const auto point = parse_modbus_point(values.text("map." + name), why);
      if (!point) {
        error = "parameter 'map." + name + "': " + why;
        return false;
      }
      if (name == "link_lost") {
        error = "parameter 'map.link_lost': link_lost is the device's own signal; give the I/O another name";
        return false;
      }
      points[name] = *point;
    }
    if (points.empty()) {
      error = "parameter 'io': io modbus needs the machine's I/O mapped, e.g. map.chuck_close: \"coil 3\"";
      return false;
    }
    ModbusLink link;
    link.host = values.text("modbus.host");
    link.port = static_cast<int>(values.integer("modbus.port"));
    link.unit = static_cast<int>(values.integer("modbus.unit"));
    link.poll_s = values.number("modbus.poll_s");
    link.timeout_s = values.number("modbus.timeout_s");
    link.backoff_s = values.number("modbus.backoff_s");
    link.backoff_max_s = std::max(link.backoff_s, values.number("modbus.backoff_max_s"));
    auto io = std::make_unique<ModbusIo>(std::move(link), std::move(points));
    modbus_ = io.get();
    io_ = std::move(io);
    return true;
  }

  /// A new outage fails the running command with the Modbus error; link_lost follows the link.
  void watch_link() {
    const LinkState link = modbus_->link();
    // The signal goes out before the failed status, so the net sees both when it tests the place's output
    // transitions; after it, a run to idle could end between the two.
    const int lost = link.up ? 0 : 1;
    if (lost != link_lost_) {
      link_lost_ = lost;
      host().signal("link_lost", lost);
      if (lost == 0) host().log(1, "Modbus link to " + modbus_->where() + " is up");
    }
    if (link.faults != faults_seen_) {
      faults_seen_ = link.faults;
      if (running_ != 0) {
        fail(std::exchange(running_, 0), running_name_ + ": " + link.error);
      } else {
        host().log(2, "the Modbus link is down: " + link.error);
      }
    }
    for (const auto& [name, value] : modbus_->registers()) {
      const auto it = sampled_.find(name);
      if (it != sampled_.end() && it->second == value) continue;
      sampled_[name] = value;
      host().sample(name, {value});
    }
  }

  // The net sees failed:PLACE; the operator reads why in the log.
  void fail(std::uint64_t seq, const std::string& why) {
    host().log(2, "command " + std::to_string(seq) + " failed: " + why);
    failed(seq, why);
  }

  [[nodiscard]] bool is_output(const std::string& name) const {
    const auto names = io_->outputs();
    return std::find(names.begin(), names.end(), name) != names.end();
  }

  void advance(double now) {
    while (next_step_ < steps_->size()) {
      const IoStep& s = (*steps_)[next_step_];
      if (s.kind == IoStep::Kind::SET) {
        io_->set_output(s.signal, s.value);
      } else if (!io_->settled() || io_->input(s.signal) != s.value) {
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
  ModbusIo* modbus_ = nullptr;  ///< io_ when it is the Modbus backend
  std::string what_;            ///< "lathe", "feeder" or "machine", for messages
  std::uint64_t faults_seen_ = 0;
  int link_lost_ = -1;          ///< the link_lost signal last raised; -1 before the first
  std::map<std::string, double> sampled_;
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
