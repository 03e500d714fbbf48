// SPDX-License-Identifier: Apache-2.0
// `cellnet replay RECORD [--net NET] [--json]`: re-runs a record's inputs against its net (or a changed one) and
// says where the firing sequences differ. Exit 0 when they are the same, 4 when they differ.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/engine/replay.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"
#include "trace_record.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

/// Firings shown on each side of the first difference.
constexpr std::size_t CONTEXT = 3;
/// Notes printed before the rest is summed up.
constexpr std::size_t MAX_NOTES = 5;

/// The inputs of a record (signals from outside the net, end statuses, acknowledgements, choices, samples) and
/// its firings.
struct RecordedRun {
  std::vector<engine::ReplayInput> inputs;
  std::vector<std::string> firings;
  std::vector<double> firing_times;
};

RecordedRun recorded_run(const Record& record) {
  std::map<std::string, TracedSignal> signals;
  auto learn_signals = [&](const json& list) {
    signals.clear();
    for (const auto& s : list) {
      signals[s.at("name").get<std::string>()] = {s.at("name").get<std::string>(), s.at("kind").get<std::string>(),
                                                  s.value("alarm", false)};
    }
  };
  learn_signals(record.header.at("net").at("signals"));
  RecordedRun run;
  for (const auto& e : record.events) {
    const std::string type = e.value("type", "");
    const double t = e.value("t", 0.0);
    const std::uint64_t batch = run.firings.size();
    if (type == "reload" && e.contains("net") && e["net"].contains("file")) {
      // The tracer wrote the reloaded net's file and signals beside the event.
      run.inputs.push_back({engine::ReplayInput::Kind::RELOAD, e["net"]["file"].get<std::string>(), false,
                            engine::CommandStatus::DONE, t, batch, {}});
      if (e.contains("signals")) learn_signals(e["signals"]);
    } else if (type == "force") {
      // A forced gate holds the value the event gives (forced, or what it fell back to on release).
      run.inputs.push_back({engine::ReplayInput::Kind::SIGNAL, e.value("signal", ""), e.value("value", false),
                            engine::CommandStatus::DONE, t, batch, {}});
    } else if (type == "choice") {
      // The upper level's choice in an external conflict: it lets that transition win once.
      run.inputs.push_back({engine::ReplayInput::Kind::CHOICE, e.value("transition", ""), false,
                            engine::CommandStatus::DONE, t, batch, {}});
    } else if (type == "fire") {
      run.firings.push_back(e.value("transition", ""));
      run.firing_times.push_back(t);
    } else if (type == "status") {
      run.inputs.push_back({engine::ReplayInput::Kind::STATUS, e.value("place", ""), false,
                            e.value("status", "") == "done" ? engine::CommandStatus::DONE : engine::CommandStatus::FAILED, t,
                            batch, {}});
    } else if (type == "sample" && e.contains("values")) {
      // What a derived signal compares: the trace keeps a sample's first values (replay notes a missing one).
      run.inputs.push_back({engine::ReplayInput::Kind::SAMPLE, e.value("device", "") + "." + e.value("sample", ""),
                            false, engine::CommandStatus::DONE, t, batch, e["values"].get<std::vector<double>>()});
    } else if (type == "signal") {
      // Signals the engine sets itself (done:P, failed:P, timeouts, raised alarms) follow from the other
      // inputs; what comes from outside is an external or device signal, or an alarm being acknowledged.
      const std::string name = e.value("signal", "");
      const bool value = e.value("value", false);
      const auto it = signals.find(name);
      if (it == signals.end()) continue;
      const TracedSignal& s = it->second;
      const bool alarm = s.alarm || s.kind == "failed" || s.kind == "timeout";
      if (alarm && !value) {
        run.inputs.push_back({engine::ReplayInput::Kind::ACK, name, false, engine::CommandStatus::DONE, t, batch, {}});
      } else if (s.kind == "signal" && !alarm) {
        run.inputs.push_back({engine::ReplayInput::Kind::SIGNAL, name, value, engine::CommandStatus::DONE, t, batch, {}});
      }
    }
  }
  return run;
}

class ReplayCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "replay", "Re-run a record's signals and statuses against its net or NET; exit 4 where the firings differ");
    sub->add_option("RECORD", record_file_, "a record written by `cellnet trace CELL --record FILE`")->required();
    sub->add_option("--net", net_file_, "replay against this net instead of the recorded one");
    sub->add_flag("--json", json_, "the comparison as one JSON object");
    return sub;
  }

  int run() override {
    Record record;
    if (std::string error; !read_record_file(record_file_, record, error)) {
      std::cerr << error << "\n";
      return REFUSED;
    }
    if (!record.header.value("from_start", false)) {
      std::cerr << base::format_compiler_style(
                       {{record_file_, 1, 1},
                        "the record starts at event " + std::to_string(record.header.value("start_event", 0ULL)) +
                            " of a cell that had run a while; replay needs a record from the cell's start (start "
                            "the tracer within the first " +
                            std::to_string(record.header.at("net").at("trace").value("capacity", 0ULL)) + " events)"})
                << "\n";
      return REFUSED;
    }
    if (record.lost > 0) {
      std::cerr << base::format_compiler_style({{record_file_},
                                                "the tracer lost " + std::to_string(record.lost) +
                                                    " events while recording; a replay of an incomplete record "
                                                    "would mislead"})
                << "\n";
      return REFUSED;
    }
    const std::string recorded_net = record.header.value("net_file", "");
    const std::string net_path = net_file_.empty() ? recorded_net : net_file_;
    std::vector<std::string> notes;
    if (net_file_.empty() && file_hash(net_path) != record.header.value("net_hash", "")) {
      notes.push_back("the net file " + net_path + " changed since the record was made (hash " +
                      record.header.value("net_hash", "") + " then, " + file_hash(net_path) + " now)");
    }
    auto net = load_net_or_report(net_path);
    if (!net) return REFUSED;
    const auto compiled = net::compile(*net);
    const RecordedRun run = recorded_run(record);
    // A reload in the record swaps in the net the cell loaded then, as the cell did.
    const auto load_reloaded = [](const std::string& file, std::string& why) -> std::shared_ptr<const net::CompiledNet> {
      auto loaded = net::load_net(file);
      if (!loaded.ok()) {
        why = base::format_compiler_style(loaded.diagnostics);
        if (!why.empty() && why.back() == '\n') why.pop_back();
        return nullptr;
      }
      return net::compile(*loaded.net);
    };
    const auto result = engine::replay_inputs(compiled, run.inputs, 2 * run.firings.size() + 1000, load_reloaded);
    for (const auto& n : result.notes) notes.push_back(n);
    const std::vector<std::string>& replayed = result.firings;
    // A record that ended before the cell did says nothing about what came after its last event.
    const bool whole_run = record.end_reason == "cell stopped";
    const std::size_t compared = whole_run ? std::max(run.firings.size(), replayed.size()) : run.firings.size();
    std::size_t first = compared;
    for (std::size_t i = 0; i < compared; ++i) {
      if (i >= run.firings.size() || i >= replayed.size() || run.firings[i] != replayed[i]) {
        first = i;
        break;
      }
    }
    const bool same = first == compared;
    if (json_) {
      json j = {{"record", record_file_},     {"net", net_path},          {"same", same},
                {"recorded", run.firings.size()}, {"replayed", replayed.size()}, {"inputs", run.inputs.size()},
                {"notes", notes}};
      if (!same) {
        j["first_difference"] = {{"firing", first + 1},
                                 {"recorded", first < run.firings.size() ? json(run.firings[first]) : json(nullptr)},
                                 {"replayed", first < replayed.size() ? json(replayed[first]) : json(nullptr)}};
      }
      std::cout << j.dump() << "\n";
      return same ? OK : REQUIREMENT;
    }
    for (std::size_t i = 0; i < notes.size() && i < MAX_NOTES; ++i) std::cout << "replay: note: " << notes[i] << "\n";
    if (notes.size() > MAX_NOTES) std::cout << "replay: note: ... and " << notes.size() - MAX_NOTES << " more (--json lists all)\n";
    std::cout << "replay: " << record_file_ << " (" << run.firings.size() << " firings, " << run.inputs.size()
              << " inputs) against " << net_path << ": " << replayed.size() << " firings replayed\n";
    if (same) {
      std::cout << "replay: same firing sequence\n";
      return OK;
    }
    const double at = first < run.firings.size() ? run.firing_times[first]
                                                 : (first < result.firing_times.size() ? result.firing_times[first] : 0);
    std::printf("replay: differs at firing %zu (cell time %.3f s)\n", first + 1, at);
    std::printf("         %-8s %-28s %s\n", "firing", "recorded", "replayed");
    const std::size_t from = first > CONTEXT ? first - CONTEXT : 0;
    for (std::size_t i = from; i <= first + CONTEXT && (i < run.firings.size() || i < replayed.size()); ++i) {
      std::printf("  %s %-8zu %-28s %s\n", i == first ? ">>" : "  ", i + 1,
                  i < run.firings.size() ? run.firings[i].c_str() : "(none)",
                  i < replayed.size() ? replayed[i].c_str() : "(none)");
    }
    return REQUIREMENT;
  }

 private:
  std::string record_file_;
  std::string net_file_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_replay_command() { return std::make_unique<ReplayCommand>(); }

}  // namespace cellnet::cli
