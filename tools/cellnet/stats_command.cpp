// SPDX-License-Identifier: Apache-2.0
// `cellnet stats RECORD [--json] [--cycle T]`: activity durations, device utilisation, firings and cycle time of a
// record of `cellnet trace --record`, computed by the same unit as a live cell's `status --json` key `stats`.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/suggest.hpp"
#include "cellnet/runtime/cell_statistics.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "trace_record.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

bool is_text(const json& e, const char* key) { return e.contains(key) && e[key].is_string(); }

/// Feeds one event of the record to `stats`; false (with `why`) when the event lacks what its type needs.
bool feed(const json& e, runtime::CellStatistics& stats, std::string& why) {
  if (!e.contains("t") || !e["t"].is_number()) {
    why = "an event without its cell time `t`";
    return false;
  }
  const double t = e["t"].get<double>();
  const std::string type = is_text(e, "type") ? e["type"].get<std::string>() : "";
  if (type == "fire") {
    if (!is_text(e, "transition")) {
      why = "a `fire` event without its `transition`";
      return false;
    }
    stats.fired(e["transition"], t);
  } else if (type == "command" || type == "status") {
    if (!is_text(e, "place") || !e.contains("seq") || !e["seq"].is_number_unsigned()) {
      why = "a `" + type + "` event without its `place` and `seq`";
      return false;
    }
    if (type == "command") {
      stats.command_started(e["place"], is_text(e, "device") ? e["device"].get<std::string>() : "", e["seq"], t);
    } else {
      stats.command_ended(e["place"], e["seq"], t);
    }
  } else {
    stats.saw_time(t);
  }
  return true;
}

std::string cell_of(const Record& record) {
  return is_text(record.header, "cell") ? record.header["cell"].get<std::string>() : "";
}

class StatsCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "stats", "Activity durations per action place, utilisation per device, firings per transition and the cycle "
                 "time of a record");
    sub->add_option("RECORD", record_file_, "a record written by `cellnet trace CELL --record FILE`")->required();
    sub->add_flag("--json", json_, "the figures as one JSON object (the live `status --json` key `stats`)");
    sub->add_option("--cycle", cycle_,
                    "measure the cycle time between successive firings of this transition (default: the net's "
                    "`cycle:`)");
    sub->footer(
        "Durations run from a command to its end status; a device is busy while any of its commands runs. The figures "
        "cover the record's first event to its last, on the cell clock; a record started after the cell did misses "
        "the commands that were running then.");
    return sub;
  }

  int run() override {
    Record record;
    if (std::string error; !read_record_file(record_file_, record, error)) {
      std::cerr << error << "\n";
      return REFUSED;
    }
    const json& net = record.header.contains("net") && record.header["net"].is_object() ? record.header["net"] : json();
    std::vector<std::string> transitions;
    if (net.contains("transitions") && net["transitions"].is_array()) {
      for (const auto& t : net["transitions"]) {
        if (t.is_object() && is_text(t, "id")) transitions.push_back(t["id"]);
      }
    }
    std::string cycle = cycle_;
    if (cycle.empty() && net.contains("net") && net["net"].is_object() && is_text(net["net"], "cycle")) {
      cycle = net["net"]["cycle"];
    }
    if (!cycle_.empty() && std::find(transitions.begin(), transitions.end(), cycle_) == transitions.end()) {
      std::cerr << base::format_compiler_style({{record_file_, 1, 1}, "--cycle '" + cycle_ +
                                                                        "' is not a transition of the recorded net" +
                                                                        base::did_you_mean(cycle_, transitions)})
                << "\n";
      return REFUSED;
    }
    double from = 0;
    for (const auto& e : record.events) {
      if (e.contains("t") && e["t"].is_number()) {
        from = e["t"].get<double>();
        break;
      }
    }
    runtime::CellStatistics stats(cycle, from);
    for (std::size_t i = 0; i < record.events.size(); ++i) {
      std::string why;
      if (!feed(record.events[i], stats, why)) {
        std::cerr << base::format_compiler_style({{record_file_, static_cast<int>(record.event_lines[i]), 1}, why})
                  << "\n";
        return REFUSED;
      }
    }
    if (json_) {
      json j = stats.to_json(from);
      j["record"] = record_file_;
      j["cell"] = cell_of(record);
      j["lost"] = record.lost;
      std::cout << j.dump(2) << "\n";
      return OK;
    }
    std::cout << "stats: " << record_file_ << " (cell " << cell_of(record) << ", "
              << record.events.size() << " events)\n";
    if (record.lost > 0) {
      std::cout << "stats: note: the tracer lost " << record.lost << " events while recording; the figures miss them\n";
    }
    stats.print(std::cout, from);
    return OK;
  }

 private:
  std::string record_file_;
  std::string cycle_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_stats_command() { return std::make_unique<StatsCommand>(); }

}  // namespace cellnet::cli
