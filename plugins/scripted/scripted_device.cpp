// The scripted device: stands in for a device that does not exist yet, so a net can run under
// `cellnet run` before its hardware or simulator is written. Every command ends after a set duration;
// chosen commands fail; signals rise at set times. Parameters (all optional):
//   duration: 1.0            seconds every command takes
//   duration.GRASP: 2.5      ... one command name
//   fail.GRASP: 3            the 3rd GRASP fails (failed:PLACE), the others end well
//   fail_reason.GRASP: gripper jammed   what the device says when a GRASP fails ("scripted failure")
//   set.part_present: 4.0    raises DEVICE.part_present 4 s (cell clock) after the device starts
//   summary.GRASP: parts_delivered   reports how many GRASPs ended well as the sample
//                            summary.parts_delivered, which the supervisor prints at exit
//   write.IDENTIFY: part_pose=120,80,30,1   writes a shared variable when the command starts; refused -> fails
//   expect.CHECK: pose=1,2   reads a shared variable when the command starts; another value -> fails
// and, for stand-ins in a simulated cell (the world of plugins/sim):
//   move.GRASP: AT_STATION>IN_HAND   when the command ends well, the first part AT_STATION is IN_HAND
//   present.parts_present: AT_STATION   when any command ends, DEVICE.parts_present = any part AT_STATION
//   log_commands: true       logs a line for each command it starts (how tests see a command run once)
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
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

/// `NAME=v1,v2,...` of write./expect. parameters.
bool parse_assignment(const std::string& text, std::pair<std::string, std::vector<double>>& out) {
  const auto eq = text.find('=');
  if (eq == 0 || eq == std::string::npos) return false;
  out.first = text.substr(0, eq);
  std::istringstream in(text.substr(eq + 1));
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    out.second.push_back(std::strtod(item.c_str(), &end));
    if (item.empty() || *end != '\0') return false;
  }
  return !out.second.empty();
}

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
      } else if (key.rfind("fail_reason.", 0) == 0) {
        reasons_[key.substr(12)] = value;
      } else if (key.rfind("summary.", 0) == 0) {
        if (value.empty()) {
          error = key + " must name the summary (e.g. parts_delivered)";
          return false;
        }
        summaries_[key.substr(8)] = value;
      } else if (key.rfind("write.", 0) == 0 || key.rfind("expect.", 0) == 0) {
        std::pair<std::string, std::vector<double>> assignment;
        if (!parse_assignment(value, assignment)) {
          error = key + " must be VARIABLE=number,number,..., not '" + value + "'";
          return false;
        }
        (key[0] == 'w' ? writes_ : expects_)[key.substr(key.find('.') + 1)] = std::move(assignment);
      } else if (key.rfind("move.", 0) == 0) {
        const auto arrow = value.find('>');
        const auto from = parse_state(value.substr(0, arrow));
        const auto to = arrow == std::string::npos ? std::nullopt : parse_state(value.substr(arrow + 1));
        if (!from || !to) {
          error = key + " must be FROM>TO with part states (AT_STATION, IN_HAND, ON_MOBILE, DELIVERED, DROPPED), not '" +
                  value + "'";
          return false;
        }
        moves_[key.substr(5)] = {*from, *to};
      } else if (key.rfind("present.", 0) == 0) {
        const auto state = parse_state(value);
        if (!state) {
          error = key + " must be a part state (AT_STATION, IN_HAND, ...), not '" + value + "'";
          return false;
        }
        presence_[key.substr(8)] = *state;
      }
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
