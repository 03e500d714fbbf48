// SPDX-License-Identifier: Apache-2.0
// The scripted device: stands in for a device that does not exist yet, so a net can run under
// `cellnet run` before its hardware or simulator is written. Every command ends after a set duration;
// chosen commands fail; signals rise at set times; in a simulated cell (the world of plugins/sim) a command may
// move a part and report where parts are. Its parameters (all optional) are the table in parameters() below
// (`cellnet device --plugin scripted --describe` prints it), e.g. `duration.GRASP: 2.5`, `fail.GRASP: 3`.
// `log_commands: true` is how tests see a command run once.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/plugin/device.hpp"
#include "cellnet/sim/world.hpp"

namespace {

using cellnet::sim::PartState;

std::optional<PartState> parse_state(const std::string& text) {
  static const std::pair<const char*, PartState> NAMES[] = {
      {"AT_STATION", PartState::AT_STATION}, {"IN_HAND", PartState::IN_HAND},     {"ON_MOBILE", PartState::ON_MOBILE},
      {"DELIVERED", PartState::DELIVERED},   {"DROPPED", PartState::DROPPED}};
  for (const auto& [name, state] : NAMES) {
    if (text == name) return state;
  }
  return std::nullopt;
}

using cellnet::plugin::ParamSpec;
using cellnet::plugin::ParamType;

/// `NAME=v1,v2,...` of write./expect. parameters: the numbers are read as the SDK reads a list.
bool parse_assignment(const std::string& text, std::pair<std::string, std::vector<double>>& out) {
  static const ParamSpec VALUES{.name = "value", .type = ParamType::NUMBERS};
  const auto eq = text.find('=');
  if (eq == 0 || eq == std::string::npos) return false;
  std::string error;
  const auto values = cellnet::plugin::parse_value(VALUES, "value", text.substr(eq + 1), error);
  if (!values) return false;
  out = {text.substr(0, eq), values->numbers};
  return true;
}

class ScriptedDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const ParamSpec> parameters() {
    static const ParamSpec table[] = {
        {.name = "duration", .type = ParamType::SECONDS, .default_value = "1", .help = "seconds every command takes"},
        {.name = "duration.*", .type = ParamType::SECONDS, .help = "duration.COMMAND: seconds one command takes"},
        {.name = "fail.*", .type = ParamType::INTEGER, .help = "fail.COMMAND: N: the Nth such command fails", .min = 1},
        {.name = "fail_reason.*", .type = ParamType::STRING,
         .help = "fail_reason.COMMAND: what a failed COMMAND says (default: scripted failure)"},
        {.name = "set.*", .type = ParamType::SECONDS,
         .help = "set.SIGNAL: S raises DEVICE.SIGNAL S seconds after the device starts"},
        {.name = "clear.*", .type = ParamType::STRING,
         .help = "clear.SIGNAL: COMMAND#N lowers DEVICE.SIGNAL when the Nth COMMAND starts (a feeder that runs empty)"},
        {.name = "summary.*", .type = ParamType::STRING,
         .help = "summary.COMMAND: NAME reports how many such commands ended well as summary.NAME"},
        {.name = "write.*", .type = ParamType::STRING,
         .help = "write.COMMAND: VARIABLE=n,n,... writes a shared variable when the command starts"},
        {.name = "expect.*", .type = ParamType::STRING,
         .help = "expect.COMMAND: VARIABLE=n,n,... fails the command unless the variable holds that"},
        {.name = "move.*", .type = ParamType::STRING,
         .help = "move.COMMAND: FROM>TO moves the first part in state FROM to TO when the command ends well"},
        {.name = "present.*", .type = ParamType::STRING,
         .help = "present.SIGNAL: STATE sets DEVICE.SIGNAL to whether any part is in STATE when a command ends"},
        {.name = "log_commands", .type = ParamType::BOOL, .default_value = "false",
         .help = "log a line for each command started"},
    };
    return table;
  }

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    default_duration_ = values->number("duration");
    log_commands_ = values->flag("log_commands");
    for (const auto& command : values->members("duration.*")) durations_[command] = values->number("duration." + command);
    for (const auto& signal : values->members("set.*")) pending_signals_[signal] = values->number("set." + signal);
    for (const auto& command : values->members("fail.*")) {
      failures_[command] = static_cast<unsigned long>(values->integer("fail." + command));
    }
    for (const auto& command : values->members("fail_reason.*")) reasons_[command] = values->text("fail_reason." + command);
    for (const auto& command : values->members("summary.*")) {
      const std::string& summary = values->text("summary." + command);
      if (summary.empty()) {
        error = "summary." + command + " must name the summary (e.g. parts_delivered)";
        return false;
      }
      summaries_[command] = summary;
    }
    for (const char* family : {"write.", "expect."}) {
      for (const auto& command : values->members(std::string(family) + "*")) {
        const std::string key = family + command;
        std::pair<std::string, std::vector<double>> assignment;
        if (!parse_assignment(values->text(key), assignment)) {
          error = key + " must be VARIABLE=number,number,..., not '" + values->text(key) + "'";
          return false;
        }
        (family[0] == 'w' ? writes_ : expects_)[command] = std::move(assignment);
      }
    }
    for (const auto& command : values->members("move.*")) {
      const std::string& value = values->text("move." + command);
      const auto arrow = value.find('>');
      const auto from = parse_state(value.substr(0, arrow));
      const auto to = arrow == std::string::npos ? std::nullopt : parse_state(value.substr(arrow + 1));
      if (!from || !to) {
        error = "move." + command +
                " must be FROM>TO with part states (AT_STATION, IN_HAND, ON_MOBILE, DELIVERED, DROPPED), not '" +
                value + "'";
        return false;
      }
      moves_[command] = {*from, *to};
    }
    for (const auto& signal : values->members("clear.*")) {
      const std::string& value = values->text("clear." + signal);
      const auto hash = value.find('#');
      unsigned long nth = 0;
      if (hash != std::string::npos && hash > 0 && hash + 1 < value.size() &&
          value.find_first_not_of("0123456789", hash + 1) == std::string::npos) {
        nth = std::stoul(value.substr(hash + 1));
      }
      if (nth == 0) {
        error = "clear." + signal + " must be COMMAND#N with N from 1 (e.g. TURN#3), not '" + value + "'";
        return false;
      }
      clears_[value.substr(0, hash)].push_back({signal, nth});
    }
    for (const auto& signal : values->members("present.*")) {
      const std::string& value = values->text("present." + signal);
      const auto state = parse_state(value);
      if (!state) {
        error = "present." + signal + " must be a part state (AT_STATION, IN_HAND, ...), not '" + value + "'";
        return false;
      }
      presence_[signal] = *state;
    }
    if (!moves_.empty() || !presence_.empty()) {
      world_ = cellnet::sim::World::attach(params, error);
      if (!world_.attached()) return false;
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
    if (const auto c = clears_.find(command.command); c != clears_.end()) {
      for (const auto& [signal, nth] : c->second) {
        if (counts_[command.command] == nth) host().signal(signal, 0);
      }
    }
    const auto reason = reasons_.find(command.command);
    why_ = reason == reasons_.end() ? "scripted failure" : reason->second;
    if (const auto w = writes_.find(command.command); w != writes_.end()) {
      if (!host().write(w->second.first, w->second.second.data(), w->second.second.size())) {
        fails_ = true;
        why_ = "write of shared variable '" + w->second.first + "' refused";
      }
    }
    if (const auto e = expects_.find(command.command); e != expects_.end()) {
      std::vector<double> seen(e->second.second.size(), 0.0);
      if (host().read(e->second.first, seen.data(), seen.size()) < 0 || seen != e->second.second) {
        fails_ = true;
        why_ = "shared variable '" + e->second.first + "' does not hold the expected value";
      }
    }
    command_ = command.command;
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
      if (!fails_) move_part();
      // Signals go out before the status, so the net sees them when it tests the place's output transitions.
      for (const auto& [signal, state] : presence_) {
        const bool any = world_.update([state = state](cellnet::sim::WorldState& w) {
          for (std::uint32_t i = 0; i < w.part_count; ++i) {
            if (w.parts[i].state == state) return true;
          }
          return false;
        });
        host().signal(signal, any ? 1 : 0);
      }
      if (fails_) {
        failed(seq, why_);
      } else {
        // The report goes first: after done() the net may go idle before a later sample arrives.
        if (auto it = summaries_.find(command_); it != summaries_.end()) {
          host().sample("summary." + it->second, {static_cast<double>(++completed_[command_])});
        }
        done(seq);
      }
    }
    return CELLNET_OK;
  }

  void move_part() {
    const auto m = moves_.find(command_);
    if (m == moves_.end()) return;
    world_.update([&](cellnet::sim::WorldState& w) {
      for (std::uint32_t i = 0; i < w.part_count; ++i) {
        if (w.parts[i].state == m->second.first) {
          w.parts[i].state = m->second.second;
          return;
        }
      }
    });
  }

  void stop() override {
    if (const auto seq = pending_.cancel()) failed(seq, "stopped");
  }

 private:
  double default_duration_ = 1.0;
  std::map<std::string, double> durations_;
  std::map<std::string, unsigned long> failures_;
  std::map<std::string, std::string> reasons_;  ///< command -> what its failure says
  std::map<std::string, unsigned long> counts_;
  std::map<std::string, double> pending_signals_;
  std::map<std::string, std::vector<std::pair<std::string, unsigned long>>> clears_;  ///< command -> (signal, Nth)
  std::map<std::string, std::string> summaries_;  ///< command -> summary name
  std::map<std::string, unsigned long> completed_;  ///< command -> commands that ended well
  std::string command_;                           ///< the running command's name
  double started_ = 0;
  cellnet::plugin::TimedCommand pending_;
  bool fails_ = false;
  std::string why_;
  std::map<std::string, std::pair<std::string, std::vector<double>>> writes_;
  std::map<std::string, std::pair<std::string, std::vector<double>>> expects_;
  std::map<std::string, std::pair<PartState, PartState>> moves_;
  std::map<std::string, PartState> presence_;
  cellnet::sim::World world_;
  bool log_commands_ = false;
};

}  // namespace

CELLNET_REGISTER_DEVICE(ScriptedDevice, "scripted")
