// SPDX-License-Identifier: Apache-2.0
// `cellnet sim NET [--signals FILE] [--seed N] [--steps N] [--until T] [--json]`: the token game, no devices.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/engine/simulator.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

std::vector<std::string> marked_places(const net::CompiledNet& net, std::span<const std::uint32_t> marking) {
  std::vector<std::string> out;
  for (net::PlaceId p = 0; p < marking.size(); ++p) {
    if (marking[p] == 0) continue;
    out.push_back(marking[p] == 1 ? net.place_ids[p] : net.place_ids[p] + "*" + std::to_string(marking[p]));
  }
  return out;
}

/// Prints every event as a readable line or a JSON line.
class Printer final : public engine::SimObserver {
 public:
  Printer(const net::CompiledNet& net, const engine::Simulator& sim, bool as_json)
      : net_(net), sim_(sim), json_(as_json) {}

  void on_fire(const engine::FiringEvent& e) override {
    const auto marked = marked_places(net_, sim_.engine().marking());
    if (json_) {
      emit({{"t", e.time}, {"type", "fire"}, {"seq", e.seq}, {"transition", net_.transition_ids[e.transition]},
            {"marked", marked}});
      return;
    }
    std::string list;
    for (std::size_t i = 0; i < marked.size() && i < 12; ++i) list += (i ? " " : "") + marked[i];
    if (marked.size() > 12) list += " ... (+" + std::to_string(marked.size() - 12) + ")";
    line(e.time, "fire", pad(net_.transition_ids[e.transition], 28) + " marked: " + list);
  }
  void on_command(const engine::CommandEvent& e) override {
    const auto& a = net_.actions[e.action];
    if (json_) {
      json j{{"t", e.time}, {"type", "command"}, {"command_seq", e.command_seq}, {"place", net_.place_ids[e.place]},
             {"device", a.device}, {"command", a.command}};
      if (!a.program.empty()) j["program"] = a.program;
      if (!a.positions.empty()) j["positions"] = a.positions;
      if (!a.params.empty()) j["params"] = a.params;
      emit(j);
      return;
    }
    std::string text = pad(a.device + "." + a.command, 28) + " place " + net_.place_ids[e.place];
    if (!a.program.empty()) text += " program " + a.program;
    line(e.time, "command", text);
  }
  void on_signal(const engine::SignalEvent& e) override {
    const auto& s = net_.signals[e.signal];
    const bool alarm = s.kind == net::GateKind::TIMEOUT || s.kind == net::GateKind::FAILED;
    if (alarm && !e.value) {  // raising is shown as an ALARM line; clearing (ack, or a new command) here
      if (json_) {
        emit({{"t", e.time}, {"type", "alarm_cleared"}, {"alarm", s.name}});
      } else {
        line(e.time, "cleared", s.name);
      }
      return;
    }
    if (s.kind != net::GateKind::SIGNAL) return;  // done:P is shown as a `status` line
    if (json_) {
      emit({{"t", e.time}, {"type", "signal"}, {"signal", s.name}, {"value", e.value}});
      return;
    }
    line(e.time, "signal", s.name + " = " + (e.value ? "1" : "0"));
  }
  void on_alarm(const engine::AlarmEvent& e) override {
    if (json_) {
      emit({{"t", e.time}, {"type", "alarm"}, {"alarm", net_.signals[e.signal].name}, {"place", net_.place_ids[e.place]}});
      return;
    }
    line(e.time, "ALARM", net_.signals[e.signal].name + " (place " + net_.place_ids[e.place] + ")");
  }
  void on_status(net::PlaceId place, engine::CommandStatus status, double time) override {
    const char* word = status == engine::CommandStatus::DONE ? "done" : "failed";
    if (json_) {
      emit({{"t", time}, {"type", "status"}, {"place", net_.place_ids[place]}, {"status", word}});
      return;
    }
    line(time, "status", pad(net_.place_ids[place], 28) + " " + word);
  }

 private:
  static std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
  }
  static void line(double t, const char* kind, const std::string& text) {
    std::printf("%10.3f  %-8s %s\n", t, kind, text.c_str());
  }
  static void emit(const json& j) { std::cout << j.dump() << "\n"; }

  const net::CompiledNet& net_;
  const engine::Simulator& sim_;
  bool json_;
};

class SimCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("sim", "Play the token game: fire the net against a signals script or random signals");
    sub->add_option("NET", net_, "net file")->required();
    sub->add_option("--signals", signals_, "signals script (see nets/README.md); without it signals are random");
    sub->add_option("--seed", seed_, "seed for random signals, durations and `random` arbitration");
    sub->add_option("--steps", steps_, "stop after this many firings (default 100000, 1000 with random signals)");
    sub->add_option("--until", until_, "stop at this simulated time in seconds");
    sub->add_flag("--json", json_, "one JSON object per line instead of text");
    return sub;
  }

  int run() override {
    auto net = load_net_or_report(net_);
    if (!net) return REFUSED;
    if (seed_) net->seed = *seed_;
    auto compiled = net::compile(*net);
    engine::SimScript script;
    engine::SimOptions options;
    if (!signals_.empty()) {
      auto parsed = engine::read_sim_script(signals_);
      parsed.diagnostics.append(engine::check_sim_script(parsed.script, *compiled));
      if (!parsed.diagnostics.ok()) {
        std::cerr << base::format_compiler_style(parsed.diagnostics);
        return REFUSED;
      }
      script = std::move(parsed.script);
    } else {
      options.random = true;
      options.seed = seed_.value_or(0);
      options.max_firings = 1000;
    }
    if (steps_) options.max_firings = *steps_;
    if (until_) options.max_time = *until_;
    engine::Simulator sim(compiled, std::move(script), options);
    Printer printer(*compiled, sim, json_);
    sim.add_observer(&printer);
    const engine::SimSummary summary = sim.run();
    const auto marked = marked_places(*compiled, summary.final_marking);
    if (json_) {
      std::cout << json{{"type", "summary"}, {"t", summary.end_time}, {"firings", summary.firings},
                        {"commands", summary.commands}, {"commands_per_device", summary.commands_per_device},
                        {"alarms", summary.alarms}, {"stop", summary.stop_reason}, {"stop_detail", summary.stop_detail},
                        {"marked", marked}}
                       .dump()
                << "\n";
      return OK;
    }
    std::string devices;
    for (const auto& [d, n] : summary.commands_per_device) devices += (devices.empty() ? "" : ", ") + d + " " + std::to_string(n);
    std::string list;
    for (const auto& m : marked) list += (list.empty() ? "" : " ") + m;
    std::printf("sim: %llu firings, %llu commands%s, %llu alarms; stopped at t=%.3f (%s)\nsim: final marking: %s\n",
                static_cast<unsigned long long>(summary.firings), static_cast<unsigned long long>(summary.commands),
                devices.empty() ? "" : (" (" + devices + ")").c_str(), static_cast<unsigned long long>(summary.alarms),
                summary.end_time,
                (summary.stop_reason + (summary.stop_detail.empty() ? "" : ": " + summary.stop_detail)).c_str(),
                list.empty() ? "(empty)" : list.c_str());
    return OK;
  }

 private:
  std::string net_;
  std::string signals_;
  std::optional<std::uint64_t> seed_;
  std::optional<std::uint64_t> steps_;
  std::optional<double> until_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_sim_command() { return std::make_unique<SimCommand>(); }

}  // namespace cellnet::cli
